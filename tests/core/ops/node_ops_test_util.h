// Helpers for the node-mode operation tests: short id lists, and the corpus of
// test skeletons every operation's undo check runs over.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "testing/test_skeletons.h"
#include "testing/real_skeletons.h"

namespace skeletonlab::testing {

inline std::vector<NodeId> Ids(std::initializer_list<std::uint64_t> ids) {
  std::vector<NodeId> out;
  for (std::uint64_t id : ids) out.push_back(NodeId{id});
  return out;
}

inline Link L(std::uint64_t a, std::uint64_t b) { return MakeLink(NodeId{a}, NodeId{b}); }

inline Node MakeNode(std::uint64_t id, const Vec3& p, double r, bool articulation = false) {
  Node n;
  n.id = NodeId{id};
  n.position = p;
  n.radius = r;
  n.articulation = articulation;
  return n;
}

// The hand-made skeletons and the real ones of the test data after them.
inline std::vector<NamedSkeleton> NodeOpsCorpus() {
  return AllTestSkeletons();
}

// Up to `count` ids of `s` spread evenly over its sorted ids (all of them when
// it has no more), so that pairwise loops stay small on real skeletons.
inline std::vector<NodeId> SpreadIds(const Skeleton& s, std::size_t count) {
  std::vector<NodeId> ids = s.SortedIds();
  if (ids.size() <= count) return ids;
  std::vector<NodeId> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(ids[i * ids.size() / count]);
  return out;
}

}  // namespace skeletonlab::testing
