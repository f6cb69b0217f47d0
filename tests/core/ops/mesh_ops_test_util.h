// Helpers shared by the tests of the mesh operations.
#pragma once

#include <vector>

#include "testing/test_skeletons.h"
#include "testing/real_skeletons.h"

namespace skeletonlab::testing {

// Every test skeleton: the hand-made ones, and the real ones.
inline std::vector<NamedSkeleton> MeshOpsTestSkeletons() {
  return AllTestSkeletons();
}

// The mean of the node positions. REQUIRES: !s.empty().
inline Vec3 MeanPosition(const Skeleton& s) {
  Vec3 sum = Vec3::Zero();
  s.ForEachNode([&](const Node& n) { sum += n.position; });
  return sum / static_cast<double>(s.NodeCount());
}

}  // namespace skeletonlab::testing
