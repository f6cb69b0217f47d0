#include "skeletonlab/io/cskel_format.h"

#include <gtest/gtest.h>

#include "core/io/io_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/io/file.h"
#include "testing/real_skeletons.h"
#include "testing/test_skeletons.h"

namespace skeletonlab {
namespace {

using testing::Build;
using testing::ExpectInvalidAt;
using testing::MustRead;

TEST(ReadCskelTest, ReadsVerticesAndEdgeRecordsIgnoringFloatsAndLists) {
  StatusOr<std::string> text =
      ReadTextFile(testing::TestDataPath("skeletons/quirks/cskel_basic.cskel"));
  ASSERT_OK(text);
  ImportResult r = MustRead(ReadCskel, *text);
  // Regression (docs/architecture.md, "The original tool's defects"): the
  // original loader read garbage coordinates.
  EXPECT_EQ(r.skeleton,
            Build({{0, 0, 0, 0, 0}, {1, 1.5, 0, 0, 0}, {2, 3, 0, 0, 0}, {3, 3, 1.25, 0, 0}},
                  {{0, 1}, {1, 2}, {2, 3}}))
      << r.report.Summary();
  EXPECT_EQ(r.report.Count(repair_kind::kIgnoredFields), 3u);
  EXPECT_EQ(r.report.Count(repair_kind::kNoRadii), 4u);
  EXPECT_EQ(r.report.format, SkeletonFormat::kCskel);
}

TEST(ReadCskelTest, RepairsDanglingSelfAndRepeatedEdges) {
  ImportResult r = MustRead(
      ReadCskel, "2 4\n0 0 0\n1 0 0\n0 1 0 0 0 0\n1 0 0 0 0 0\n1 1 0 0 0 0\n0 5 0 0 0 0\n");
  EXPECT_EQ(r.skeleton.LinkCount(), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kDuplicateLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kSelfLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kMissingNodeLinks), 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kMissingNodeLinks)->lines, std::vector<std::int64_t>{7});
}

TEST(ReadCskelTest, RefusesMalformedInputWithLineNumbers) {
  ExpectInvalidAt(ReadCskel, "", 1, "EMPTY_FILE");
  ExpectInvalidAt(ReadCskel, "2\n", 1, "TRUNCATED");
  ExpectInvalidAt(ReadCskel, "2 1\n0 0 0\n1 0\n", 3, "TRUNCATED");
  ExpectInvalidAt(ReadCskel, "2 1\n0 0 0\n1 0 0\n0 1 0 0 0 3 1\n", 4, "TRUNCATED");
  ExpectInvalidAt(ReadCskel, "1 0\n0 0 0\n7\n", 3, "COUNT_MISMATCH");
  ExpectInvalidAt(ReadCskel, "1 0\n0 inf 0\n", 2, "NON_FINITE");
  ExpectInvalidAt(ReadCskel, "1 0\n0 x 0\n", 2, "PARSE_ERROR");
  ExpectInvalidAt(ReadCskel, "-1 0\n", 1, "PARSE_ERROR");
  ExpectInvalidAt(ReadCskel, "2 1\n0 0 0\n1 0 0\n0 1 0 0 0 -2\n", 4, "PARSE_ERROR");
  ExpectInvalidAt(ReadCskel, "99999999999 0\n0 0 0\n", 2, "TRUNCATED");
}

TEST(CskelRoundTripTest, TopologyAndPositions) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    ImportResult back = MustRead(ReadCskel, WriteCskel(original, &report));
    EXPECT_EQ(back.skeleton.NodeCount(), original.NodeCount()) << name;
    EXPECT_EQ(back.skeleton.LinkCount(), original.LinkCount()) << name;
    EXPECT_EQ(CountComponents(back.skeleton), CountComponents(original)) << name;
    std::vector<NodeId> ids = original.SortedIds();
    for (std::size_t k = 0; k < ids.size(); ++k)
      EXPECT_EQ(back.skeleton.Get(NodeId{k}).position, original.Get(ids[k]).position) << name;
    EXPECT_TRUE(report.Lost("radii")) << name;
  }
}

}  // namespace
}  // namespace skeletonlab
