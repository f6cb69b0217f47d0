#include "skeletonlab/io/obj_format.h"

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

ImportResult Obj(std::string_view text, std::optional<double> tolerance = std::nullopt) {
  return MustRead([&](std::string_view t) { return ReadObj(t, tolerance); }, text);
}

TEST(ReadObjTest, WeldsDuplicateVertices) {
  StatusOr<std::string> text =
      ReadTextFile(testing::TestDataPath("skeletons/quirks/obj_duplicate_vertices.obj"));
  ASSERT_OK(text);
  ImportResult r = Obj(*text);
  EXPECT_EQ(r.skeleton, Build({{0, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {2, 2, 0, 0, 0}, {3, 1, 1, 0, 0}},
                              {{0, 1}, {1, 2}, {1, 3}}))
      << r.report.Summary();
  EXPECT_EQ(r.report.Count(repair_kind::kWeldedPoints), 2u);
  EXPECT_EQ(r.report.Find(repair_kind::kWeldedPoints)->lines, (std::vector<std::int64_t>{5, 7}));
  EXPECT_EQ(r.report.Count(repair_kind::kExtraValues), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kIgnoredRecords), 2u);  // "o skeleton", "f 1 2 4"
  EXPECT_EQ(r.report.format, SkeletonFormat::kObj);
}

TEST(ReadObjTest, PolylinesNegativeIndicesAndMissingVertices) {
  ImportResult r = Obj("v 0 0 0\nv 1 0 0\nv 2 0 0\nl 1 2 3\nv 3 0 0\nl -2 -1\nl 4 9\nl 0 1\n");
  EXPECT_EQ(r.skeleton.LinkCount(), 3u);
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{2}, NodeId{3}));
  EXPECT_EQ(r.report.Count(repair_kind::kMissingNodeLinks), 2u);
  EXPECT_EQ(r.report.Find(repair_kind::kMissingNodeLinks)->lines,
            (std::vector<std::int64_t>{7, 8}));
}

TEST(ReadObjTest, UnusedVerticesAreIsolatedNodes) {
  ImportResult r = Obj("v 0 0 0\nv 1 0 0\nv 5 5 5\nl 1 2\n");
  EXPECT_EQ(r.skeleton.NodeCount(), 3u);
  EXPECT_EQ(r.report.Count(repair_kind::kIsolatedNodes), 1u);
}

TEST(ReadObjTest, RefusesMalformedInputWithLineNumbers) {
  auto read = [](std::string_view t) { return ReadObj(t); };
  ExpectInvalidAt(read, "", 1, "EMPTY_FILE");
  ExpectInvalidAt(read, "v 0 0 0\nv 1 0\n", 2, "PARSE_ERROR");
  ExpectInvalidAt(read, "v 0 0 0\nv 1 0 nan\n", 2, "NON_FINITE");
  ExpectInvalidAt(read, "v 0 0 0\nv 1 0 0\nl 1\n", 3, "PARSE_ERROR");
  ExpectInvalidAt(read, "v 0 0 0\nv 1 0 0\nl 1 two\n", 3, "PARSE_ERROR");
}

TEST(ObjRoundTripTest, TopologyAndPositions) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    ImportResult back = Obj(WriteObj(original, &report));
    EXPECT_TRUE(report.Lost("radii")) << name;
    EXPECT_EQ(report.Lost("articulation flags"), CountKinds(original).articulation > 0) << name;
    if (report.Lost("coincident nodes")) {
      // The neuron has samples at the same position as their parent: they merge.
      EXPECT_EQ(name, "neuron");
      std::size_t merged = 0;
      for (const auto& l : report.lost)
        if (l.what == "coincident nodes") merged = l.count;
      EXPECT_EQ(back.skeleton.NodeCount() + merged, original.NodeCount());
      EXPECT_EQ(back.report.Count(repair_kind::kWeldedPoints), merged);
      continue;
    }
    EXPECT_EQ(back.skeleton.NodeCount(), original.NodeCount()) << name;
    EXPECT_EQ(back.skeleton.LinkCount(), original.LinkCount()) << name;
    EXPECT_EQ(CountComponents(back.skeleton), CountComponents(original)) << name;
    std::vector<NodeId> ids = original.SortedIds();
    for (std::size_t k = 0; k < ids.size(); ++k)
      EXPECT_EQ(back.skeleton.Get(NodeId{k}).position, original.Get(ids[k]).position) << name;
  }
}

}  // namespace
}  // namespace skeletonlab
