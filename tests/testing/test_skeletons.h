// Hand-made test skeletons with known topology. Ids are given in the comments;
// coordinates are simple so expected results can be written exactly.
#pragma once

#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab::testing {

struct NodeSpec {
  std::uint64_t id;
  double x, y, z, r;
  bool articulation = false;
};

// Builds a skeleton from explicit nodes and links (aborts the test on error).
Skeleton Build(const std::vector<NodeSpec>& nodes,
               const std::vector<std::pair<std::uint64_t, std::uint64_t>>& links);

// 0-1-2-...-(n-1) along +x, spacing 1, radius 0.25.
Skeleton MakeChain(int n);
// Centre 0 at the origin; `arms` arms of `length` nodes each, arm k along a
// different direction; ids follow arm by arm (1..length, length+1..2 length, ...).
Skeleton MakeStar(int arms, int length);
// A cycle of n joints (a ring), radius 0.2, on the unit circle scaled by n/6.
Skeleton MakeRing(int n);
// A lasso: branching node 0 with a looping branch 0-1-2-3-0 and a tail 0-4-5.
Skeleton MakeLasso();
// A theta: branching nodes 0 and 1 joined by three paths 0-2-1, 0-3-4-1, 0-5-6-7-1.
Skeleton MakeTheta();
// A "human": torso chain with two branching nodes, four limbs, articulations at
// elbows and knees. 17 nodes, a tree.
Skeleton MakeHuman();
// Two components: a chain 0-1-2 and a star centred at 10 with arms 11, 12, 13.
Skeleton MakeTwoComponents();
// A random tree of n nodes with random positions and radii (deterministic in seed).
Skeleton MakeRandomTree(int n, unsigned seed);
// MakeStar(4, 3) with annotations: the centre is a fork point (type 5), each
// arm a neurite type (2, 3, 4, 2), the arm ends tagged "ends" and node 5
// three tags (one non-ASCII, one with a space). No soma and no lock, so every
// operation may change every node: the corpus tests carry types and tags
// through each operation's undo round trip.
Skeleton MakeAnnotatedStar();

struct NamedSkeleton {
  std::string name;
  Skeleton skeleton;
};
// Every hand-made skeleton above, plus a single isolated node and a two-node
// chain, for tests that run over all of them.
std::vector<NamedSkeleton> HandMadeSkeletons();

}  // namespace skeletonlab::testing
