// Helpers for the branch-mode operation tests: short ids and links, reading a
// branch back as a polyline, and the corpus of test skeletons every
// operation's apply / validate / undo check runs over.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/real_skeletons.h"

namespace skeletonlab::testing::branchops {

inline NodeId N(std::uint64_t id) { return NodeId{id}; }
inline Link Ln(std::uint64_t a, std::uint64_t b) { return MakeLink(NodeId{a}, NodeId{b}); }
inline std::vector<NodeId> Ids(std::initializer_list<std::uint64_t> ids) {
  std::vector<NodeId> out;
  for (std::uint64_t id : ids) out.push_back(NodeId{id});
  return out;
}

// The hand-made skeletons, and the real ones of the test data.
inline std::vector<NamedSkeleton> Corpus() {
  return AllTestSkeletons();
}

// The nodes of the chain that starts at leaf `start`, in order (for chains and
// leaf-ending walks in tests). REQUIRES: `start` is a leaf or isolated.
inline std::vector<NodeId> ChainFrom(const Skeleton& s, NodeId start) {
  std::vector<NodeId> out{start};
  NodeId prev = start, cur = start;
  for (;;) {
    std::span<const NodeId> nb = s.Neighbors(cur);
    NodeId next{};
    bool found = false;
    for (NodeId n : nb)
      if (n != prev) {
        next = n;
        found = true;
        break;
      }
    if (!found || (cur != start && nb.size() != 2)) break;
    prev = cur;
    cur = next;
    out.push_back(cur);
  }
  return out;
}

inline std::vector<Vec3> PositionsOf(const Skeleton& s, const std::vector<NodeId>& ids) {
  std::vector<Vec3> out;
  for (NodeId id : ids) out.push_back(s.Get(id).position);
  return out;
}

inline std::vector<double> RadiiOf(const Skeleton& s, const std::vector<NodeId>& ids) {
  std::vector<double> out;
  for (NodeId id : ids) out.push_back(s.Get(id).radius);
  return out;
}

// EXPECT that a and b are within `tol` of each other, coordinate by coordinate.
inline ::testing::AssertionResult Near(const Vec3& a, const Vec3& b, double tol) {
  if ((a - b).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "(" << a.transpose() << ") vs (" << b.transpose() << "), tolerance " << tol;
}

}  // namespace skeletonlab::testing::branchops
