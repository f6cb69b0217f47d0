#include "skeletonlab/io/cg_format.h"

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

ImportResult Cg(std::string_view text) { return MustRead(ReadCg, text); }
void CgInvalid(std::string_view text, std::int64_t line, std::string_view reason) {
  ExpectInvalidAt(ReadCg, text, line, reason);
}
std::string Quirk(std::string_view name) {
  StatusOr<std::string> text =
      ReadTextFile(testing::TestDataPath("skeletons/quirks/" + std::string(name)));
  EXPECT_TRUE(text.ok()) << text.status().ToString();
  return text.ok() ? *text : std::string();
}

const Skeleton kChain4 = Build({{0, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {2, 2, 0, 0, 0}, {3, 2, 1, 0, 0}},
                               {{0, 1}, {1, 2}, {2, 3}});

TEST(ReadCgTest, OneBasedFileGivesIdsInFileOrder) {
  ImportResult r = Cg(Quirk("cg_one_based.cg"));
  EXPECT_EQ(r.skeleton, kChain4) << Skeleton::Describe(kChain4, r.skeleton);
  const Repair* base = r.report.Find(repair_kind::kIndexBase);
  ASSERT_NE(base, nullptr);
  EXPECT_NE(base->message.find("1-based"), std::string::npos) << base->message;
  EXPECT_EQ(base->lines, std::vector<std::int64_t>{8});  // "e 3 4": index NV
  EXPECT_EQ(r.report.Count(repair_kind::kNoRadii), 4u);
  EXPECT_EQ(r.report.format, SkeletonFormat::kCg);
}

TEST(ReadCgTest, InfersTheZeroBasedDialect) {
  ImportResult r = Cg(Quirk("cg_zero_based.cg"));
  EXPECT_EQ(r.skeleton, kChain4) << Skeleton::Describe(kChain4, r.skeleton);
  const Repair* base = r.report.Find(repair_kind::kIndexBase);
  ASSERT_NE(base, nullptr);
  EXPECT_NE(base->message.find("0-based"), std::string::npos) << base->message;
  EXPECT_EQ(base->lines, std::vector<std::int64_t>{6});  // "e 0 1"
}

TEST(ReadCgTest, WithoutEvidenceTheFormatsOneBasedDefinitionHolds) {
  ImportResult r = Cg(Quirk("cg_no_base_evidence.cg"));
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{0}, NodeId{1}));
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{1}, NodeId{2}));
  EXPECT_EQ(r.skeleton.Degree(NodeId{3}), 0u);
  EXPECT_NE(r.report.Find(repair_kind::kIndexBase)->message.find("definition"), std::string::npos);
  EXPECT_EQ(r.report.Count(repair_kind::kIsolatedNodes), 1u);
}

TEST(ReadCgTest, BothIndexZeroAndNvPicksTheBaseWithFewerDanglingEdges) {
  // Read 0-based, one index (3) names no vertex; read 1-based, three (0, 0, 0) do.
  ImportResult r = Cg("# D:3 NV:3 NE:3\nv 0 0 0\nv 1 0 0\nv 2 0 0\ne 0 1\ne 1 0\ne 3 0\n");
  EXPECT_NE(r.report.Find(repair_kind::kIndexBase)->message.find("0-based"), std::string::npos);
  EXPECT_EQ(r.skeleton.LinkCount(), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kMissingNodeLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kDuplicateLinks), 1u);
}

TEST(ReadCgTest, ExtraValueOnVLinesIsIgnoredAndReported) {
  ImportResult r = Cg(Quirk("cg_extra_values.cg"));
  EXPECT_EQ(r.skeleton.Get(NodeId{0}).radius, 0.0);
  const Repair* extra = r.report.Find(repair_kind::kExtraValues);
  ASSERT_NE(extra, nullptr);
  EXPECT_EQ(extra->count, 3u);
  EXPECT_EQ(extra->lines, (std::vector<std::int64_t>{2, 3, 4}));
}

TEST(ReadCgTest, DimensionFourMakesTheFourthValueTheRadius) {
  ImportResult r = Cg(Quirk("cg_d4.cg"));
  EXPECT_EQ(r.skeleton.Get(NodeId{0}).radius, 0.5);
  EXPECT_EQ(r.skeleton.Get(NodeId{2}).radius, 0.3);
  EXPECT_EQ(r.report.Count(repair_kind::kHeaderDimension), 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kNoRadii), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kExtraValues), nullptr);
  // D:4 with 3 values: read as points, noted.
  ImportResult three = Cg("# D:4 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 1 2\n");
  EXPECT_NE(three.report.Find(repair_kind::kHeaderDimension)->message.find("3 values"),
            std::string::npos);
  EXPECT_EQ(three.report.Count(repair_kind::kNoRadii), 2u);
}

TEST(ReadCgTest, CgrVariantCarriesRadii) {
  ImportResult r = MustRead(ReadCgr, Quirk("cgr_radius.cgr"));
  EXPECT_EQ(r.skeleton,
            Build({{0, 0, 0, 0, 0.5}, {1, 1, 0, 0, 0.4}, {2, 2, 0, 0, 0.3}}, {{0, 1}, {1, 2}}));
  EXPECT_EQ(r.report.format, SkeletonFormat::kCgr);
  EXPECT_EQ(r.report.Find(repair_kind::kNoRadii), nullptr);
  ExpectInvalidAt(ReadCgr, "# D:3 NV:2 NE:0\nv 0 0 0 1\nv 1 0 0\n", 3, "PARSE_ERROR");
  ExpectInvalidAt(ReadCgr, "# D:3 NV:1 NE:0\nv 0 0 0 -1\n", 2, "NEGATIVE_RADIUS");
}

TEST(ReadCgTest, EdgesToVerticesThatDoNotExistAreDropped) {
  ImportResult r = Cg(Quirk("cg_missing_vertex.cg"));
  EXPECT_EQ(r.skeleton.LinkCount(), 2u);
  const Repair* missing = r.report.Find(repair_kind::kMissingNodeLinks);
  ASSERT_NE(missing, nullptr);
  EXPECT_EQ(missing->count, 2u);
  EXPECT_EQ(missing->lines, (std::vector<std::int64_t>{7, 8}));
  // Negative indices too.
  EXPECT_EQ(Cg("# D:3 NV:2 NE:2\nv 0 0 0\nv 1 0 0\ne 1 2\ne -4 1\n")
                .report.Count(repair_kind::kMissingNodeLinks),
            1u);
}

TEST(ReadCgTest, HeaderOnlyFileIsAnEmptySkeleton) {
  ImportResult r = Cg(Quirk("cg_empty.cg"));
  EXPECT_TRUE(r.skeleton.empty());
  EXPECT_EQ(r.report.Count(repair_kind::kEmpty), 1u);
  EXPECT_EQ(r.report.components, 0u);
}

TEST(ReadCgTest, MissingHeaderIsAcceptedAndReported) {
  ImportResult r = Cg("v 0 0 0\nv 1 0 0\ne 1 2\n");
  EXPECT_EQ(r.skeleton.LinkCount(), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kHeaderRepaired), 1u);
}

// Regression (docs/architecture.md, "The original tool's defects"): the
// original .cg loader read garbage coordinates.
TEST(ReadCgTest, RegressionCoordinatesAreReadExactly) {
  ImportResult r = Cg("# D:3 NV:2 NE:1\nv -1.25e-3 7.5 123456.789\nv 0.1 0.2 0.3\ne 1 2\n");
  EXPECT_EQ(r.skeleton.Get(NodeId{0}).position, Vec3(-1.25e-3, 7.5, 123456.789));
  EXPECT_EQ(r.skeleton.Get(NodeId{1}).position, Vec3(0.1, 0.2, 0.3));
}

TEST(ReadCgTest, RefusesMalformedInputWithLineNumbers) {
  CgInvalid("", 1, "EMPTY_FILE");
  CgInvalid("# D:3 NV:3 NE:0\nv 0 0 0\nv 1 0 0\n", 3, "TRUNCATED");
  CgInvalid("# D:3 NV:2 NE:2\nv 0 0 0\nv 1 0 0\ne 1 2\n", 4, "TRUNCATED");
  CgInvalid("# D:3 NV:1 NE:0\nv 0 0 0\nv 1 0 0\n", 3, "COUNT_MISMATCH");
  CgInvalid("# D:3 NV:2 NE:0\nv 0 0 0\ne 1 1\n", 3, "COUNT_MISMATCH");  // NE:0 but an edge
  CgInvalid("# D:3 NV:3 NE:1\nv 0 0 0\nv 1 0 0\ne 1 2\n", 1, "COUNT_MISMATCH");
  CgInvalid("# D:3 NV:1 NE:0\nv 0 nan 0\n", 2, "NON_FINITE");
  CgInvalid("# D:3 NV:1 NE:0\nv 0 0\n", 2, "PARSE_ERROR");
  CgInvalid("# D:3 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 1\n", 4, "PARSE_ERROR");
  CgInvalid("# D:3 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 1 x\n", 4, "PARSE_ERROR");
  CgInvalid("# D:3 NV:1 NE:0\nv 0 0 0\nq 1 2\n", 3, "PARSE_ERROR");
  CgInvalid("# D:3 NV:x NE:0\n", 1, "PARSE_ERROR");
  CgInvalid("v 0 0 0\n# D:3 NV:1 NE:0\n", 2, "PARSE_ERROR");
  CgInvalid("# just a comment\n", 1, "EMPTY_FILE");
}

TEST(CgRoundTripTest, TopologyPositionsAndWithCgrRadii) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    ImportResult back = Cg(WriteCg(original, &report));
    ASSERT_EQ(back.skeleton.NodeCount(), original.NodeCount()) << name;
    EXPECT_EQ(back.skeleton.LinkCount(), original.LinkCount()) << name;
    EXPECT_EQ(report.Lost("radii"), MeanRadius(original) > 0) << name;
    EXPECT_EQ(CountComponents(back.skeleton), CountComponents(original)) << name;
    // Ids are renumbered in id order: node k of the sorted ids becomes k.
    std::vector<NodeId> ids = original.SortedIds();
    bool dense = true;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      EXPECT_EQ(back.skeleton.Get(NodeId{k}).position, original.Get(ids[k]).position) << name;
      dense = dense && Value(ids[k]) == k;
    }
    EXPECT_EQ(report.Lost("node ids"), !dense) << name;

    ExportReport cgr_report;
    ImportResult cgr = MustRead(ReadCgr, WriteCgr(original, &cgr_report));
    EXPECT_FALSE(cgr_report.Lost("radii"));
    for (std::size_t k = 0; k < ids.size(); ++k)
      EXPECT_EQ(cgr.skeleton.Get(NodeId{k}).radius, original.Get(ids[k]).radius) << name;
    if (dense && CountKinds(original).articulation == 0 && !testing::HasAnnotations(original)) {
      EXPECT_EQ(cgr.skeleton, original) << name;
      EXPECT_TRUE(cgr_report.lost.empty()) << cgr_report.Summary();
    }
  }
}

}  // namespace
}  // namespace skeletonlab
