#include "skeletonlab/io/polylines_format.h"

#include <gtest/gtest.h>

#include <cmath>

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

std::string Quirk(std::string_view name) {
  StatusOr<std::string> text =
      ReadTextFile(testing::TestDataPath("skeletons/quirks/" + std::string(name)));
  EXPECT_TRUE(text.ok()) << text.status().ToString();
  return text.ok() ? *text : std::string();
}

ImportResult Polylines(std::string_view text, std::optional<double> tolerance = std::nullopt) {
  return MustRead([&](std::string_view t) { return ReadPolylines(t, tolerance); }, text);
}

TEST(ReadPolylinesTest, OneRecordPerEdgeIsWeldedIntoAGraph) {
  ImportResult r = Polylines(Quirk("polylines_cgal_edges.polylines.txt"));
  EXPECT_EQ(
      r.skeleton,
      Build({{0, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {2, 2, 0, 0, 0}, {3, 3, 0, 0, 0}, {4, 1, 1, 0, 0}},
            {{0, 1}, {1, 2}, {2, 3}, {1, 4}}))
      << r.report.Summary();
  EXPECT_EQ(r.report.Count(repair_kind::kWeldedPoints), 5u);
  EXPECT_EQ(r.report.Count(repair_kind::kDuplicateLinks), 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kDuplicateLinks)->lines, std::vector<std::int64_t>{5});
  EXPECT_EQ(r.report.Count(repair_kind::kNoRadii), 5u);
  EXPECT_EQ(r.report.components, 1u);
}

TEST(ReadPolylinesTest, WeldsWithinTheRelativeDefaultTolerance) {
  ImportResult r = Polylines(Quirk("polylines_shared_points.polylines.txt"));
  EXPECT_EQ(r.skeleton.NodeCount(), 7u) << r.report.Summary();
  EXPECT_EQ(r.skeleton.LinkCount(), 5u);
  EXPECT_EQ(r.skeleton.Degree(NodeId{2}), 3u);  // the shared point is a branching node
  EXPECT_EQ(r.skeleton.Degree(NodeId{6}), 0u);  // "1 9 9 9"
  EXPECT_EQ(r.report.components, 2u);
  const Repair* weld = r.report.Find(repair_kind::kWeldedPoints);
  ASSERT_NE(weld, nullptr);
  EXPECT_EQ(weld->count, 2u);
  EXPECT_EQ(weld->lines, (std::vector<std::int64_t>{2, 3}));
  EXPECT_NE(weld->message.find("bounding-box"), std::string::npos) << weld->message;
  // The welded node keeps the first occurrence's position.
  EXPECT_EQ(r.skeleton.Get(NodeId{2}).position, Vec3(2, 0, 0));
}

TEST(ReadPolylinesTest, ToleranceParameter) {
  std::string text = Quirk("polylines_shared_points.polylines.txt");
  // Exact welding keeps 2.0000000001 apart from 2.
  ImportResult exact = Polylines(text, 0.0);
  EXPECT_EQ(exact.skeleton.NodeCount(), 8u);
  EXPECT_EQ(exact.report.Count(repair_kind::kWeldedPoints), 1u);
  EXPECT_EQ(exact.report.components, 3u);
  // A coarse tolerance merges points 1 apart into the earlier one: (0 0 0) takes
  // (1 0 0), (2 0 0) takes (3 0 0); left are 0, 2 and 4 on x, (2 2 0), (9 9 9).
  ImportResult coarse = Polylines(text, 1.0);
  EXPECT_EQ(coarse.skeleton.NodeCount(), 5u);
  EXPECT_OK(Validate(coarse.skeleton));
  EXPECT_GT(coarse.report.Count(repair_kind::kSelfLinks), 0u);
  for (double bad : {-1.0, std::nan(""), double(INFINITY)}) {
    StatusOr<ImportResult> r = ReadPolylines("1 0 0 0\n", bad);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_OPTION");
  }
}

TEST(ReadPolylinesTest, RefusesMalformedInputWithLineNumbers) {
  auto read = [](std::string_view t) { return ReadPolylines(t); };
  ExpectInvalidAt(read, "", 1, "EMPTY_FILE");
  ExpectInvalidAt(read, "2 0 0 0 1 0 0\n2 0 0 0 1 0\n", 2, "COUNT_MISMATCH");
  ExpectInvalidAt(read, "2 0 0 0 1 0 0\n\n3 0 0 0 1 0 0 2 0 0 7\n", 3, "COUNT_MISMATCH");
  ExpectInvalidAt(read, "2 0 0 0 1 nan 0\n", 1, "NON_FINITE");
  ExpectInvalidAt(read, "x 0 0 0\n", 1, "PARSE_ERROR");
  ExpectInvalidAt(read, "1 0 0 zero\n", 1, "PARSE_ERROR");
  ExpectInvalidAt(read, "0 1 2\n", 1, "COUNT_MISMATCH");
  ExpectInvalidAt(read, "999999999999 0 0 0\n", 1, "COUNT_MISMATCH");
}

TEST(PolylinesRoundTripTest, TopologyAndPositionsSurviveWelding) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    std::string text = WritePolylines(original, &report);
    ImportResult back = Polylines(text);
    EXPECT_TRUE(report.Lost("radii")) << name;
    if (report.Lost("coincident nodes")) {
      // The neuron has samples at the same position as their parent: they merge.
      EXPECT_EQ(name, "neuron");
      std::size_t merged = 0;
      for (const auto& l : report.lost)
        if (l.what == "coincident nodes") merged = l.count;
      EXPECT_EQ(back.skeleton.NodeCount() + merged, original.NodeCount());
      continue;
    }
    EXPECT_EQ(back.skeleton.NodeCount(), original.NodeCount()) << name << report.Summary();
    EXPECT_EQ(back.skeleton.LinkCount(), original.LinkCount()) << name;
    EXPECT_EQ(CountComponents(back.skeleton), CountComponents(original)) << name;
    EXPECT_EQ(CountLoops(back.skeleton), CountLoops(original)) << name;
    EXPECT_EQ(CountBranches(back.skeleton).total(), CountBranches(original).total()) << name;
  }
}

TEST(PolylinesRoundTripTest, CoincidentNodesAreReportedAsLost) {
  Skeleton s =
      Build({{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}, {2, 1, 0, 0, 1}, {3, 2, 0, 0, 1}}, {{0, 1}, {2, 3}});
  ExportReport report;
  ImportResult back = Polylines(WritePolylines(s, &report));
  EXPECT_TRUE(report.Lost("coincident nodes")) << report.Summary();
  EXPECT_EQ(back.skeleton.NodeCount(), 3u);
}

}  // namespace
}  // namespace skeletonlab
