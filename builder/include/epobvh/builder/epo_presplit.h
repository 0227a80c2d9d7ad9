#pragma once
// EPO-guided pre-splitting (issue 5), after Karras & Aila 2013 and Ganestam & Doggett 2016: before
// the build, the triangles whose boxes hold the most foreign surface are cut into pieces, each
// piece a reference with the exact bounds of the triangle's part in it (split_reference).
//
// Priority "overlap": Area((S \ {t}) ∩ box(t)), the surface of other triangles inside t's box,
// which is what t's box adds to the EPO of every node whose box it enlarges; "area": A(box(t)),
// the area-only priority of the earlier work. A triangle gets extra pieces in proportion to its
// priority, at most `budget * N` in all; each cut halves the largest piece on its longest axis.

#include <vector>

#include "epobvh/builder/reference.h"
#include "epobvh/core/cost.h"

namespace epobvh {

enum class PresplitPriority { overlap, area };

// The priority of every triangle (in parallel; the same bits for any thread count).
std::vector<double> presplit_priorities(const std::vector<Triangle>& triangles,
                                        PresplitPriority priority);

// The references after pre-splitting: in triangle order, the pieces of one triangle together.
std::vector<Reference> presplit(const std::vector<Triangle>& triangles, double budget,
                                PresplitPriority priority);

}  // namespace epobvh
