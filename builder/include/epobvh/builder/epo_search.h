#pragma once
// The `epo` builder's split search: Wald's binned object splits (the same bins, candidates and
// order as BinnedSearch, so alpha = 0 gives the `sah` tree), each candidate scored by EpoCost
// with an estimate of both children's overlap read off chopped area histograms (epo_slabs.h):
//   Area((S \ Q(L)) ∩ B_L) ≈ est(F_P, B_L) + est(Q(R), B_L ∩ B_R)
// and symmetrically for R, where est(T, B) = Area(T) * prod_k (fraction of T's area in B's
// range on axis k), the three axes taken as independent (docs/builder.md).
//
// With `spatial`, SBVH spatial splits (Stich, Friedrich and Dietrich 2009) compete with the object
// splits under the same cost: tried when the best object split's children boxes overlap by more
// than `overlap_threshold` of A(root), on equal bins of the node's box, each reference chopped
// into the bins it crosses with split_reference (exact clipping). A spatial split's children share
// the straddling triangles, so neither side's box holds surface of the sibling that is not its own
// (its overlap estimate is est(F_P, B_X) alone), and it is taken only within the node's budget of
// extra references (EpoState::budget). Applying it, a straddling reference may go whole to one
// side (SBVH's reference unsplitting, `unsplit`).

#include <optional>
#include <vector>

#include "epobvh/builder/binning.h"
#include "epobvh/builder/epo_cost.h"
#include "epobvh/builder/epo_slabs.h"
#include "epobvh/builder/split_search.h"

namespace epobvh {

struct Slabs3;  // epo_search.cpp

struct EpoSearch {
  int bins = 32;
  const std::vector<Triangle>* triangles = nullptr;
  EpoLog* log = nullptr;  // optional: records the chosen splits' estimates
  bool spatial = false;
  double overlap_threshold = 1e-5;  // of root_area
  double root_area = 0;
  bool unsplit = true;

  int bins_for(std::size_t n) const { return BinnedSearch{bins}.bins_for(n); }

  struct Split {
    BinMapping map;
    int axis = 0;
    int bin = 0;  // references in bins [0, bin) go left
    double cost = 0;
    double left_overlap = 0, right_overlap = 0;  // the estimates it was chosen with
    bool spatial_split = false;
    float pos = 0;  // the plane of a spatial split
  };

  std::optional<Split> find(const NodeInfo& node, const EpoCost& cost, const EpoState& state) const;
  Children partition(const NodeInfo& node, const Split& split) const;

 private:
  void find_spatial(const NodeInfo& node, const EpoCost& cost, const EpoState& state,
                    const Slabs3* foreign, const SlabGrid* grid, std::optional<Split>& best) const;
  Children partition_spatial(const NodeInfo& node, const Split& split) const;
};
static_assert(SplitSearch<EpoSearch, EpoCost>);

}  // namespace epobvh
