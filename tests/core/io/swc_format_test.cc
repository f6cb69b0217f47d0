#include "skeletonlab/io/swc_format.h"

#include <gtest/gtest.h>

#include "core/io/io_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/graph/validate.h"
#include "testing/real_skeletons.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using ::skeletonlab::testing::Build;

ImportResult MustRead(std::string_view text) {
  StatusOr<ImportResult> r = ReadSwc(text);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) return {};
  EXPECT_OK(Validate(r->skeleton));
  return std::move(r).value();
}

void ExpectInvalidAt(std::string_view text, std::int64_t line, std::string_view reason) {
  StatusOr<ImportResult> r = ReadSwc(text);
  ASSERT_FALSE(r.ok()) << "accepted:\n" << text;
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
  EXPECT_EQ(r.status().line(), line) << r.status().ToString();
  EXPECT_EQ(r.status().reason(), reason) << r.status().ToString();
}

TEST(ReadSwcTest, ReadsSamplesWithCommentsKeepingIds) {
  ImportResult r = MustRead(
      "# a comment\n"
      "#another\n"
      "1 1 0 0 0 2 -1\n"
      "2 3 1 0 0 0.5 1  # inline comment\n"
      "\n"
      "3 3 2 0 0 0.25 2\n");
  EXPECT_EQ(r.skeleton,
            Build({{1, 0, 0, 0, 2}, {2, 1, 0, 0, 0.5}, {3, 2, 0, 0, 0.25}}, {{1, 2}, {2, 3}}));
  EXPECT_EQ(r.report.format, SkeletonFormat::kSwc);
  EXPECT_EQ(r.report.components, 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kIgnoredFields), 3u);  // types 1, 3, 3
  EXPECT_EQ(r.report.Find(repair_kind::kSeveralRoots), nullptr);
}

TEST(ReadSwcTest, SeveralRootsGiveComponents) {
  ImportResult r = MustRead("1 0 0 0 0 1 -1\n2 0 1 0 0 1 1\n10 0 5 0 0 1 -1\n11 0 6 0 0 1 10\n");
  EXPECT_EQ(r.report.components, 2u);
  const Repair* roots = r.report.Find(repair_kind::kSeveralRoots);
  ASSERT_NE(roots, nullptr);
  EXPECT_EQ(roots->count, 2u);
  EXPECT_EQ(roots->nodes, (std::vector<NodeId>{NodeId{1}, NodeId{10}}));
}

TEST(ReadSwcTest, MissingParentsMakeRoots) {
  ImportResult r = MustRead("1 0 0 0 0 1 -1\n2 0 1 0 0 1 1\n3 0 2 0 0 1 77\n4 0 3 0 0 1 3\n");
  EXPECT_EQ(r.skeleton.LinkCount(), 2u);
  EXPECT_EQ(r.report.components, 2u);
  const Repair* missing = r.report.Find(repair_kind::kMissingParents);
  ASSERT_NE(missing, nullptr);
  EXPECT_EQ(missing->count, 1u);
  EXPECT_EQ(missing->lines, std::vector<std::int64_t>{3});
  EXPECT_EQ(missing->nodes, std::vector<NodeId>{NodeId{3}});
  EXPECT_EQ(r.report.Count(repair_kind::kSeveralRoots), 2u);
}

TEST(ReadSwcTest, RepeatedIdsExactRepeatDroppedDifferingKeptUnderNewId) {
  ImportResult r = MustRead(
      "1 0 0 0 0 1 -1\n"
      "2 0 1 0 0 1 1\n"
      "2 0 1 0 0 1 1\n"  // exact repeat: dropped
      "3 0 2 0 0 1 2\n"
      "2 0 9 9 9 0.5 3\n"  // differing: kept as node 4 (above every id), parent 3
      "5 0 3 0 0 1 2\n");  // child of 2: the first sample 2
  ASSERT_EQ(r.skeleton.NodeCount(), 5u);
  const Repair* rep = r.report.Find(repair_kind::kRepeatedIds);
  ASSERT_NE(rep, nullptr);
  EXPECT_EQ(rep->count, 2u);
  EXPECT_EQ(rep->lines, (std::vector<std::int64_t>{3, 5}));
  const Node* moved = r.skeleton.Find(NodeId{6});
  ASSERT_NE(moved, nullptr);
  EXPECT_EQ(moved->position, Vec3(9, 9, 9));
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{6}, NodeId{3}));
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{5}, NodeId{2}));
  EXPECT_EQ(r.skeleton.Get(NodeId{2}).position, Vec3(1, 0, 0));
  EXPECT_EQ(r.skeleton.LinkCount(), 4u);
}

TEST(ReadSwcTest, ZeroRadiiKeptAndNoted) {
  ImportResult r = MustRead("1 0 0 0 0 0 -1\n2 0 1 0 0 0 1\n3 0 1 1 0 1 2\n");
  EXPECT_EQ(r.report.Count(repair_kind::kZeroRadii), 2u);
  EXPECT_EQ(r.skeleton.Get(NodeId{1}).radius, 0.0);
}

TEST(ReadSwcTest, UnorderedSamplesAreLinked) {
  ImportResult r = MustRead("3 0 2 0 0 1 2\n2 0 1 0 0 1 1\n1 0 0 0 0 1 -1\n");
  EXPECT_EQ(r.skeleton,
            Build({{1, 0, 0, 0, 1}, {2, 1, 0, 0, 1}, {3, 2, 0, 0, 1}}, {{1, 2}, {2, 3}}));
  EXPECT_EQ(r.report.Count(repair_kind::kUnorderedSamples), 2u);
}

TEST(ReadSwcTest, SelfParentAndExtraColumns) {
  ImportResult r = MustRead("1 0 0 0 0 1 1\n2 0 1 0 0 1 1 0.7 extra\n");
  EXPECT_EQ(r.skeleton.LinkCount(), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kSelfLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kExtraValues), 1u);
}

TEST(ReadSwcTest, AcceptsIntegralFloatIds) {
  ImportResult r = MustRead("1.0 0 0 0 0 1 -1.0\n2 0 1 0 0 1 1.0\n");
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{1}, NodeId{2}));
}

TEST(ReadSwcTest, RefusesMalformedInputWithLineNumbers) {
  ExpectInvalidAt("", 1, "EMPTY_FILE");
  ExpectInvalidAt(" \n\t\n", 1, "EMPTY_FILE");
  ExpectInvalidAt("1 0 0 0 0 1 -1\n2 0 1 0 0 1\n", 2, "PARSE_ERROR");  // six columns
  ExpectInvalidAt("1 0 0 0 0 1 -1\n2 0 nan 0 0 1 1\n", 2, "NON_FINITE");
  ExpectInvalidAt("1 0 0 0 0 -1 -1\n", 1, "NEGATIVE_RADIUS");
  ExpectInvalidAt("1 0 0 0 0 1 -1\n2.5 0 0 0 0 1 1\n", 2, "PARSE_ERROR");
  ExpectInvalidAt("-2 0 0 0 0 1 -1\n", 1, "PARSE_ERROR");
  ExpectInvalidAt("1 soma 0 0 0 1 -1\n", 1, "PARSE_ERROR");
  ExpectInvalidAt("1 0 0 0 0 1 -1\n\n\n\x01\x02\x03\xff\n", 4, "PARSE_ERROR");
}

TEST(ReadSwcTest, RefusesSampleIdsThatLeaveNoRoomForNewNodes) {
  testing::ExpectIdsExhaustedAt(ReadSwc, "1 0 0 0 0 1 -1\n4611686018427387904 0 1 0 0 1 1\n", 2);
  testing::ExpectIdsExhaustedAt(ReadSwc, "1 0 0 0 0 1 -1\n9223372036854775807 0 1 0 0 1 1\n",
                                2);
  // A differing repeat of the largest id would get the id past it.
  testing::ExpectIdsExhaustedAt(ReadSwc,
                                "4611686018427387903 0 0 0 0 1 -1\n"
                                "4611686018427387903 0 5 0 0 1 -1\n",
                                2);
  ImportResult top = MustRead("4611686018427387903 0 0 0 0 1 -1\n");
  EXPECT_EQ(top.skeleton.next_id(), NodeId{kNodeIdLimit});
}

TEST(SwcRoundTripTest, TreesKeepIdsRadiiAndLinks) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    std::string text = WriteSwc(original, &report);
    ImportResult back = MustRead(text);
    std::size_t loops = CountLoops(original);
    EXPECT_EQ(back.skeleton.NodeCount(), original.NodeCount()) << name;
    EXPECT_EQ(back.skeleton.LinkCount() + loops, original.LinkCount()) << name;
    EXPECT_EQ(report.Lost("links closing loops"), loops > 0) << name;
    EXPECT_EQ(report.Lost("articulation flags"), CountKinds(original).articulation > 0) << name;
    EXPECT_EQ(back.report.components, CountComponents(original)) << name;
    if (loops == 0 && CountKinds(original).articulation == 0) {
      EXPECT_EQ(back.skeleton, original) << name << Skeleton::Describe(original, back.skeleton);
    }
    original.ForEachNode([&](const Node& n) {
      const Node* b = back.skeleton.Find(n.id);
      ASSERT_NE(b, nullptr) << name;
      EXPECT_EQ(b->position, n.position);
      EXPECT_EQ(b->radius, n.radius);
    });
    // Parents precede children: reading back needs no reordering.
    EXPECT_EQ(back.report.Find(repair_kind::kUnorderedSamples), nullptr) << name;
  }
}

}  // namespace
}  // namespace skeletonlab
