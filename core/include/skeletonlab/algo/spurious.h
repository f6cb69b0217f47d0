// Spurious-branch detection (`remove-spurious` and `check`,
// docs/architecture.md, "Branch mode" and "Check and extract"; paper
// section 4.3.3): a branch is spurious when the zones of influence (balls) of
// its two end nodes intersect.
//
// Pure functions on plain values; which branches are candidates at all (a
// looping branch's two ends are one node, so the test says nothing about it) is
// the caller's decision.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "skeletonlab/algo/polyline.h"

namespace skeletonlab::algo {

// The two end balls of a branch and its length (sum of its link lengths).
struct BranchEnds {
  Point a = Point::Zero();
  double radius_a = 0;
  Point b = Point::Zero();
  double radius_b = 0;
  double length = 0;
};

// distance(a, b) < scale x (radius_a + radius_b). With scale 1 this is "the
// balls intersect" (touching balls do not count). scale in model-free units,
// >= 0; scale 0 never holds.
bool EndBallsIntersect(const BranchEnds& ends, double scale);

// Indices of the spurious entries of `branches`, shortest first (ties by
// index): the order in which `remove-spurious` takes them. O(n log n).
std::vector<std::size_t> SpuriousShortestFirst(std::span<const BranchEnds> branches, double scale);

}  // namespace skeletonlab::algo
