#include "skeletonlab/doc/history.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "doc_test_edits.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ::testing::ElementsAre;

constexpr NodeId N(std::uint64_t v) { return NodeId{v}; }

std::vector<DifferenceKind> Kinds(const std::vector<Difference>& d) {
  std::vector<DifferenceKind> out;
  for (const Difference& x : d) out.push_back(x.kind);
  return out;
}

TEST(FindDifferencesTest, NoneRightAfterTheStep) {
  for (const NamedSkeleton& ns : HandMadeSkeletons()) {
    SCOPED_TRACE(ns.name);
    const Skeleton& s = ns.skeleton;
    NodeId first = s.SortedIds()[0];
    for (const Edit& e : {MoveEdit(s, first, Vec3(1, 2, 3)), AddLeafEdit(s, first, Vec3(0, 0, 1)),
                          RemoveNodeEdit(s, s.SortedIds().back())}) {
      Skeleton after = Applied(s, e);
      EXPECT_TRUE(FindDifferences(after, e).empty());
      EXPECT_OK(CheckApplicable(after, Inverse(e)));
    }
  }
}

TEST(FindDifferencesTest, ChangedAndMissingNodes) {
  Skeleton s = MakeChain(5);
  Edit step = AddLeafEdit(s, N(4), Vec3(1, 0, 0));  // node 5 and link 4-5
  Skeleton after = Applied(s, step);
  Skeleton moved = Applied(after, MoveEdit(after, N(5), Vec3(0, 1, 0)));
  std::vector<Difference> d = FindDifferences(moved, step);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].kind, DifferenceKind::kNodeChanged);
  EXPECT_EQ(d[0].node, N(5));
  EXPECT_THAT(d[0].Nodes(), ElementsAre(N(5)));

  Skeleton gone = Applied(after, RemoveNodeEdit(after, N(5)));
  d = FindDifferences(gone, step);
  EXPECT_THAT(Kinds(d), ElementsAre(DifferenceKind::kNodeMissing, DifferenceKind::kLinkMissing));
  EXPECT_THAT(d[1].Nodes(), ElementsAre(N(4), N(5)));
  EXPECT_EQ(d[1].link, MakeLink(N(4), N(5)));
}

TEST(FindDifferencesTest, RemovedNodeBackAndMissingLinkEnd) {
  Skeleton s = MakeChain(5);
  Edit step = RemoveNodeEdit(s, N(2));  // removes 2, links 1-2 2-3; adds 1-3
  Skeleton after = Applied(s, step);
  // Someone removes node 3 (the link 1-3 goes with it): reverting would need
  // node 3 for link 2-3 and finds link 1-3 missing.
  Skeleton without3 = Applied(after, RemoveNodeEdit(after, N(3)));
  std::vector<Difference> d = FindDifferences(without3, step);
  EXPECT_THAT(Kinds(d), ElementsAre(DifferenceKind::kLinkMissing, DifferenceKind::kNodeMissing));
  EXPECT_EQ(d[1].node, N(3));
  EXPECT_FALSE(CheckApplicable(without3, Inverse(step)).ok());
}

TEST(FindDifferencesTest, LinkBackAndExtraLinks) {
  Skeleton s = MakeRing(6);
  Edit step = UnlinkEdit(s, N(0), N(1));
  Skeleton after = Applied(s, step);
  Skeleton relinked = Applied(after, LinkEdit(after, N(0), N(1)));
  EXPECT_THAT(Kinds(FindDifferences(relinked, step)), ElementsAre(DifferenceKind::kLinkPresent));

  Edit add = AddLeafEdit(s, N(0), Vec3(0, 0, 1));  // node 6
  Skeleton with6 = Applied(s, add);
  Skeleton linked = Applied(with6, LinkEdit(with6, N(6), N(3)));
  std::vector<Difference> d = FindDifferences(linked, add);
  EXPECT_THAT(Kinds(d), ElementsAre(DifferenceKind::kExtraLinks));
  EXPECT_EQ(d[0].node, N(6));
}

TEST(FindDifferencesTest, ArticulationOnALinkEnd) {
  // Ring 0-1-2-3-0; the step opens it at link 2-3, so nodes 2 and 3 become
  // leaves.
  Skeleton s = MakeRing(4);
  Edit step = UnlinkEdit(s, N(2), N(3));
  Skeleton after = Applied(s, step);
  // Someone adds a leaf to node 2 and flags it: reverting would give node 2 a
  // third link while flagged.
  Skeleton grown = Applied(after, AddLeafEdit(after, N(2), Vec3(0, 0, 1)));
  Skeleton flagged = Applied(grown, ArticulationEdit(grown, N(2), true));
  std::vector<Difference> d = FindDifferences(flagged, step);
  EXPECT_THAT(Kinds(d), ElementsAre(DifferenceKind::kArticulation));
  EXPECT_EQ(d[0].node, N(2));
  EXPECT_FALSE(CheckApplicable(flagged, Inverse(step)).ok());
}

// The list is empty exactly when the revert applies, for random states.
TEST(FindDifferencesTest, EmptyExactlyWhenTheInverseApplies) {
  std::mt19937 rng(11);
  int refusals = 0, allowed = 0;
  for (int round = 0; round < 300; ++round) {
    Skeleton s = MakeRandomTree(12, round);
    std::string op;
    std::optional<Edit> step;
    while (!step || step->empty()) step = RandomEdit(s, rng, &op);
    Skeleton cur = Applied(s, *step);
    for (int k = 0; k < 3; ++k) {
      std::optional<Edit> other = RandomEdit(cur, rng, &op);
      if (other) cur = Applied(cur, *other);
    }
    bool applies = CheckApplicable(cur, Inverse(*step)).ok();
    EXPECT_EQ(FindDifferences(cur, *step).empty(), applies) << "round " << round;
    (applies ? allowed : refusals)++;
  }
  EXPECT_GT(refusals, 20);
  EXPECT_GT(allowed, 20);
}

}  // namespace
}  // namespace skeletonlab
