#include "skeletonlab/ops/remove_spurious.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "branch_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::RemoveSpurious;
using ops::RemoveSpuriousParams;

std::vector<NodeId> RemovedIds(const Edit& e) {
  std::vector<NodeId> out;
  for (const Node& n : e.removed_nodes) out.push_back(n.id);
  return out;
}

// Branching node 0 (radius 1) with two short arms whose leaf balls reach it,
// 1 (length 0.5) and 2 (length 0.8), and `long_arms` long arms.
Skeleton ShortArms(int long_arms) {
  std::vector<NodeSpec> nodes = {{0, 0, 0, 0, 1.0}, {1, 0.5, 0, 0, 0.2}, {2, 0, 0.8, 0, 0.1}};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links = {{0, 1}, {0, 2}};
  std::uint64_t id = 3;
  for (int a = 0; a < long_arms; ++a) {
    double dir = a == 0 ? 1 : -1;
    std::uint64_t prev = 0;
    for (int k = 1; k <= 3; ++k, ++id) {
      nodes.push_back({id, dir * 2.0 * k, -1.0 * a, 0, 0.3});
      links.emplace_back(prev, id);
      prev = id;
    }
  }
  return Build(nodes, links);
}

TEST(RemoveSpuriousTest, ShortestFirstThenTheBranchesTheRemovalCreates) {
  // With one long arm, removing the shortest arm (1) leaves 0 a joint: the arm
  // 2 becomes part of a chain between two leaves, which is never removed.
  Skeleton s = ShortArms(1);
  StatusOr<OpResult> r = RemoveSpurious(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1}));
  EXPECT_EQ(r->report.branches, std::vector<Link>{Ln(0, 1)});
  EXPECT_EQ(r->report.nodes, Ids({0}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveSpuriousTest, RepeatsUntilNoneIsLeft) {
  Skeleton s = ShortArms(2);  // 0 stays branching after the first removal
  StatusOr<OpResult> r = RemoveSpurious(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2}));
  EXPECT_EQ(r->report.branches, (std::vector<Link>{Ln(0, 1), Ln(0, 2)}));
  const auto& v = r->report.values;
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], (std::pair<std::string, double>{"removed_branches", 2}));
  EXPECT_EQ(v[1], (std::pair<std::string, double>{"removed_nodes", 2}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(KindOf(after, N(0)), NodeKind::kJoint);
}

TEST(RemoveSpuriousTest, InternalBranchesMergeAtTheMidpointAndTheMovedNodeIsRechecked) {
  // 0 (0,0,0) and 1 (0.9,0,0), radius 0.5, linked: spurious. Leaf 4 of 1 at
  // (0,0.7,0), radius 0.35, is 1.14 from 1 (not spurious) but 0.83 < 0.85 from
  // the merged node at (0.45,0,0).
  Skeleton s = Build({{0, 0, 0, 0, 0.5},
                      {1, 0.9, 0, 0, 0.5},
                      {2, -3, 1, 0, 0.2},
                      {3, -3, -1, 0, 0.2},
                      {4, 0, 0.7, 0, 0.35},
                      {5, 4, 0, 0, 0.2}},
                     {{0, 1}, {0, 2}, {0, 3}, {1, 4}, {1, 5}});
  StatusOr<OpResult> r = RemoveSpurious(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 4}));
  // The second branch did not exist before: it is named by its reference.
  EXPECT_EQ(r->report.branches, (std::vector<Link>{Ln(0, 1), Ln(0, 4)}));
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(0.45, 0, 0));
  EXPECT_EQ(r->edit.changed_nodes[0].after.radius, 0.5);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Degree(N(0)), 3u);
  EXPECT_TRUE(after.HasLink(N(0), N(5)));
}

// Regression (docs/architecture.md, "The original tool's defects"):
// spurious-branch removal created duplicate links and split skeletons.
TEST(RemoveSpuriousTest, ParallelShortPathsLeaveNoDuplicateLinkAndNoSplit) {
  // 0 and 1 joined by two short paths 0-2-1 and 0-3-1, each with a long tail.
  Skeleton s = Build({{0, 0, 0, 0, 0.5},
                      {1, 0.8, 0, 0, 0.5},
                      {2, 0.4, 0.1, 0, 0.1},
                      {3, 0.4, -0.3, 0, 0.1},
                      {4, -3, 0, 0, 0.2},
                      {5, 4, 0, 0, 0.2}},
                     {{0, 2}, {2, 1}, {0, 3}, {3, 1}, {0, 4}, {1, 5}});
  StatusOr<OpResult> r = RemoveSpurious(s, {});
  ASSERT_OK(r);
  // 0-2-1 is shorter: removed and 1 merged into 0; 3 is then a leaf of 0 within
  // its ball and goes too. What is left is the chain 4-0-5.
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2, 3}));
  EXPECT_EQ(r->report.branches, (std::vector<Link>{Ln(0, 2), Ln(0, 3)}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.LinkCount(), 2u);
  EXPECT_TRUE(after.HasLink(N(0), N(4)));
  EXPECT_TRUE(after.HasLink(N(0), N(5)));
  EXPECT_EQ(CountComponents(after), 1u);
}

TEST(RemoveSpuriousTest, LoopingBranchesAndRingsAreNeverRemoved) {
  Skeleton s = MakeLasso();
  RemoveSpuriousParams p;
  p.scale = 100;  // every end ball reaches every other
  StatusOr<OpResult> r = RemoveSpurious(s, p);
  ASSERT_OK(r);
  // The tail goes; the loop stays (and is a ring afterwards).
  EXPECT_EQ(RemovedIds(r->edit), Ids({4, 5}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountBranches(after).ring, 1u);
  EXPECT_TRUE(RemoveSpurious(MakeRing(5), p)->edit.empty());
  EXPECT_TRUE(RemoveSpurious(MakeChain(3), p)->edit.empty());
}

TEST(RemoveSpuriousTest, AListRestrictsTheCandidates) {
  Skeleton s = ShortArms(2);
  RemoveSpuriousParams p;
  p.branches = {Ln(0, 2)};
  StatusOr<OpResult> r = RemoveSpurious(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({2}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  p.branches = {Ln(3, 4)};  // a long arm: not spurious
  EXPECT_TRUE(RemoveSpurious(s, p)->edit.empty());
}

TEST(RemoveSpuriousTest, ScaleWidensTheTest) {
  Skeleton s = ShortArms(2);
  RemoveSpuriousParams p;
  p.scale = 0;
  EXPECT_TRUE(RemoveSpurious(s, p)->edit.empty());
  p.scale = 0.45;  // 0.5 < 0.45 x 1.2 = 0.54 holds, 0.8 < 0.45 x 1.1 does not
  StatusOr<OpResult> r = RemoveSpurious(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1}));
}

TEST(RemoveSpuriousTest, RefusesBadParameters) {
  Skeleton s = ShortArms(2);
  RemoveSpuriousParams p;
  p.scale = -1;
  StatusOr<OpResult> r = RemoveSpurious(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "BAD_SCALE");
  p.scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_CODE(RemoveSpurious(s, p), kInvalidArgument);
  p.scale = 1;
  p.branches = {Ln(0, 40)};
  r = RemoveSpurious(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({40}));
}

TEST(RemoveSpuriousTest, ApplyValidateUndoAndNothingIsLeftOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : Corpus()) {
    for (double scale : {1.0, 2.0, 5.0}) {
      RemoveSpuriousParams p;
      p.scale = scale;
      StatusOr<OpResult> r = RemoveSpurious(named.skeleton, p);
      ASSERT_OK(r);
      Skeleton after;
      ASSERT_TRUE(ApplyValidateUndo(named.skeleton, r->edit, &after))
          << named.name << " scale " << scale;
      EXPECT_EQ(r->report.branches.size(), r->report.values[0].second);
      // Repeated until none is left: a second run finds nothing.
      StatusOr<OpResult> again = RemoveSpurious(after, p);
      ASSERT_OK(again);
      EXPECT_TRUE(again->edit.empty())
          << named.name << " scale " << scale << ": " << again->report.summary;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
