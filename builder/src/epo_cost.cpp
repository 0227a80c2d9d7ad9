#include "epobvh/builder/epo_cost.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

auto key(const EpoLog::Entry& e) {
  return std::make_tuple(e.bounds.lo.x, e.bounds.lo.y, e.bounds.lo.z, e.bounds.hi.x, e.bounds.hi.y,
                         e.bounds.hi.z, e.size);
}

std::vector<EpoLog::Entry> sorted(std::vector<EpoLog::Entry> v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return key(a) < key(b) || (key(a) == key(b) && a.value < b.value);
  });
  return v;
}

// The triangles of `refs` in increasing order, each once (a node may hold several pieces of one
// triangle after pre-splitting).
std::vector<std::uint32_t> triangles_of(std::span<const Reference> refs) {
  std::vector<std::uint32_t> t(refs.size());
  for (std::size_t i = 0; i < refs.size(); ++i) t[i] = refs[i].tri;
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

}  // namespace

void EpoLog::add_estimate(const Boxf& b, std::size_t size, double v) {
  std::lock_guard lock(m_);
  estimates_.push_back({b, std::uint32_t(size), v});
}

void EpoLog::add_exact(const Boxf& b, std::size_t size, double v, std::size_t foreign) {
  std::lock_guard lock(m_);
  exact_.push_back({b, std::uint32_t(size), v});
  foreign_total_ += foreign;
}

std::vector<EpoLog::Entry> EpoLog::estimates() const {
  std::lock_guard lock(m_);
  return sorted(estimates_);
}

std::vector<EpoLog::Entry> EpoLog::exact() const {
  std::lock_guard lock(m_);
  return sorted(exact_);
}

const EpoLog::Entry* find_entry(const std::vector<EpoLog::Entry>& v, const Boxf& b,
                                std::uint32_t size) {
  const EpoLog::Entry probe{b, size, -INFINITY};
  auto it = std::lower_bound(v.begin(), v.end(), probe, [](const auto& x, const auto& y) {
    return key(x) < key(y) || (key(x) == key(y) && x.value < y.value);
  });
  return it != v.end() && key(*it) == key(probe) ? &*it : nullptr;
}

double EpoCost::weight(std::size_t n) const {
  const double leaf = cost.c_i * double(n);
  if (!depth_weight || n <= std::size_t(max_leaf)) return leaf;
  const double path = cost.c_t * (1 + 2 * std::log2(double(n) / max_leaf)) + cost.c_i * max_leaf;
  return std::min(leaf, path);
}

EpoState child_foreign(const std::vector<Triangle>& triangles, const EpoState& parent,
                       const NodeInfo& child, const NodeInfo& sibling, bool unique) {
  // Candidates: the parent's foreign triangles, then the sibling's outside Q(child) (for object
  // splits the sides share no triangle; spatial splits put straddling triangles on both).
  std::vector<std::uint32_t> cand;
  cand.reserve(parent.foreign.size() + sibling.size());
  for (const ForeignTriangle& f : parent.foreign) cand.push_back(f.tri);
  if (unique) {
    for (const Reference& r : sibling.refs) cand.push_back(r.tri);
  } else {
    // In reference order, as in the unique case, so that a tree without duplicated references
    // is the same bits either way.
    const std::vector<std::uint32_t> mine = triangles_of(child.refs),
                                     theirs = triangles_of(sibling.refs);
    std::vector<char> taken(theirs.size(), 0);
    for (const Reference& r : sibling.refs) {
      const auto k =
          std::size_t(std::lower_bound(theirs.begin(), theirs.end(), r.tri) - theirs.begin());
      if (taken[k] || std::binary_search(mine.begin(), mine.end(), r.tri)) continue;
      taken[k] = 1;
      cand.push_back(r.tri);
    }
  }

  const Boxd box(child.bounds);
  auto scan = [&](std::size_t b, std::size_t e, std::vector<ForeignTriangle>& out) {
    for (std::size_t i = b; i < e; ++i) {
      const Triangle& t = triangles[cand[i]];
      if (!t.bounds().overlaps(child.bounds)) continue;
      const double a = clipped_area(t, box);
      if (a > 0) out.push_back({cand[i], a});
    }
  };
  EpoState s;
  constexpr std::size_t kChunk = 4096;
  if (cand.size() <= 2 * kChunk) {
    scan(0, cand.size(), s.foreign);
  } else {
    std::vector<std::vector<ForeignTriangle>> part((cand.size() + kChunk - 1) / kChunk);
    parallel_chunks(cand.size(), kChunk,
                    [&](std::size_t b, std::size_t e) { scan(b, e, part[b / kChunk]); });
    for (const auto& p : part) s.foreign.insert(s.foreign.end(), p.begin(), p.end());
  }
  for (const ForeignTriangle& f : s.foreign) s.foreign_area += f.area;
  return s;
}

std::pair<EpoState, EpoState> EpoCost::child_states(const NodeInfo& node, const State& s,
                                                    const Children& c) const {
  std::pair<EpoState, EpoState> r;
  r.first = child_foreign(*triangles, s, c.left, c.right, unique_refs);
  r.second = child_foreign(*triangles, s, c.right, c.left, unique_refs);
  const double nl = double(c.left.size()), nr = double(c.right.size());
  const double left = std::max(0.0, s.budget - (nl + nr - double(node.size())));
  r.first.budget = left * nl / (nl + nr);
  r.second.budget = left - r.first.budget;
  if (log) {
    log->add_exact(c.left.bounds, c.left.size(), r.first.foreign_area, r.first.foreign.size());
    log->add_exact(c.right.bounds, c.right.size(), r.second.foreign_area, r.second.foreign.size());
  }
  return r;
}

}  // namespace epobvh
