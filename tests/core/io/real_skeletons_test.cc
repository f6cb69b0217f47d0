// The real files of tests/data/skeletons, with the quirks they are known for.
#include "testing/real_skeletons.h"

#include <gtest/gtest.h>

#include "skeletonlab/graph/topology.h"
#include "skeletonlab/graph/validate.h"
#include "skeletonlab/io/file.h"
#include "skeletonlab/io/skel_format.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using testing::LoadTestSkeleton;

TEST(RealSkeletonsTest, CactusSkelWithItsQuirks) {
  ImportResult r = LoadTestSkeleton("cactus.skel");
  EXPECT_OK(Validate(r.skeleton));
  EXPECT_EQ(r.report.nodes, 180u);
  EXPECT_EQ(r.report.links, 179u);
  EXPECT_EQ(r.report.components, 1u);
  EXPECT_EQ(CountLoops(r.skeleton), 0u);
  // Header "D Cx Cy Cz ..." accepted and reported on line 1.
  const Repair* header = r.report.Find(repair_kind::kHeaderRepaired);
  ASSERT_NE(header, nullptr);
  EXPECT_EQ(header->lines, std::vector<std::int64_t>{1});
  // Every link listed from both ends, nothing one-sided or duplicated.
  EXPECT_EQ(r.report.Count(repair_kind::kLinksListedTwice), 179u);
  EXPECT_EQ(r.report.Find(repair_kind::kOneSidedLinks), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kDuplicateLinks), nullptr);
  // Trailing spaces do not disturb the values: node 0 is "0 0.025076 0.332951
  // 0.000401 0.057771 2 169 10 ".
  const Node& n0 = r.skeleton.Get(NodeId{0});
  EXPECT_EQ(n0.position, Vec3(0.025076, 0.332951, 0.000401));
  EXPECT_EQ(n0.radius, 0.057771);
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{0}, NodeId{169}));
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{0}, NodeId{10}));
}

TEST(RealSkeletonsTest, CactusFileReallyHasTrailingSpaces) {
  StatusOr<std::string> text = ReadTextFile(testing::TestDataPath("skeletons/cactus.skel"));
  ASSERT_OK(text);
  EXPECT_NE(text->find(" \n"), std::string::npos);
  EXPECT_EQ(text->rfind("D Cx Cy Cz", 0), 0u);
}

TEST(RealSkeletonsTest, DinoSkel) {
  ImportResult r = LoadTestSkeleton("dino.skel");
  EXPECT_OK(Validate(r.skeleton));
  EXPECT_EQ(r.report.nodes, 199u);
  EXPECT_EQ(r.report.links, 198u);
  EXPECT_EQ(r.report.components, 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kHeaderRepaired), nullptr);
}

TEST(RealSkeletonsTest, NeuronSwc) {
  ImportResult r = LoadTestSkeleton("neuron.swc");
  EXPECT_OK(Validate(r.skeleton));
  EXPECT_EQ(r.report.nodes, 847u);
  EXPECT_EQ(r.report.links, 846u);
  EXPECT_EQ(r.report.components, 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kSeveralRoots), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kMissingParents), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kRepeatedIds), nullptr);
}

TEST(RealSkeletonsTest, CatalogueLoadsEverything) {
  std::vector<testing::NamedSkeleton> real = testing::RealSkeletons();
  ASSERT_EQ(real.size(), 3u);
  EXPECT_EQ(real[0].name, "cactus");
  EXPECT_EQ(real[1].name, "dino");
  EXPECT_EQ(real[2].name, "neuron");
  for (const auto& [name, s] : real) {
    EXPECT_FALSE(s.empty()) << name;
    EXPECT_OK(Validate(s));
  }
  EXPECT_EQ(testing::AllTestSkeletons().size(), testing::HandMadeSkeletons().size() + 3);
}

TEST(RealSkeletonsTest, RealSkelFilesRoundTripExactly) {
  for (const char* file : {"cactus.skel", "dino.skel"}) {
    Skeleton s = LoadTestSkeleton(file).skeleton;
    StatusOr<ImportResult> back = ReadSkel(WriteSkel(s));
    ASSERT_OK(back);
    EXPECT_EQ(back->skeleton, s) << file;
  }
}

}  // namespace
}  // namespace skeletonlab
