#include "skeletonlab/io/skel_format.h"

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

constexpr char kHeader[] = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n";

ImportResult MustRead(std::string_view text) {
  StatusOr<ImportResult> r = ReadSkel(text);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) return {};
  EXPECT_OK(Validate(r->skeleton));
  return std::move(r).value();
}

void ExpectInvalidAt(std::string_view text, std::int64_t line, std::string_view reason) {
  StatusOr<ImportResult> r = ReadSkel(text);
  ASSERT_FALSE(r.ok()) << "accepted:\n" << text;
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
  EXPECT_EQ(r.status().line(), line) << r.status().ToString();
  EXPECT_EQ(r.status().reason(), reason) << r.status().ToString();
}

TEST(ReadSkelTest, ReadsStandardFileWithLinksFromBothEnds) {
  std::string text = std::string(kHeader) +
                     "3\n"
                     "0 0 0 0 0.5 1 1\n"
                     "1 1 0 0 0.25 2 0 2\n"
                     "2 2 0 0 0.125 1 1\n";
  ImportResult r = MustRead(text);
  EXPECT_EQ(r.skeleton,
            Build({{0, 0, 0, 0, 0.5}, {1, 1, 0, 0, 0.25}, {2, 2, 0, 0, 0.125}}, {{0, 1}, {1, 2}}));
  EXPECT_EQ(r.report.format, SkeletonFormat::kSkel);
  EXPECT_EQ(r.report.nodes, 3u);
  EXPECT_EQ(r.report.links, 2u);
  EXPECT_EQ(r.report.components, 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kLinksListedTwice), 2u);
  EXPECT_EQ(r.report.Find(repair_kind::kHeaderRepaired), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kDuplicateLinks), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kOneSidedLinks), nullptr);
}

TEST(ReadSkelTest, AcceptsAndReportsHeaderTypo) {
  ImportResult r = MustRead("D Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n1\n7 1 2 3 0.5 0\n");
  const Repair* h = r.report.Find(repair_kind::kHeaderRepaired);
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(h->lines, std::vector<std::int64_t>{1});
  EXPECT_NE(h->message.find("D Cx"), std::string::npos) << h->message;
  EXPECT_EQ(r.skeleton.NodeCount(), 1u);
}

TEST(ReadSkelTest, AcceptsAnyNonNumericHeaderAndAMissingOne) {
  EXPECT_EQ(MustRead("whatever tool wrote this\n1\n0 0 0 0 1 0\n")
                .report.Count(repair_kind::kHeaderRepaired),
            1u);
  ImportResult no_header = MustRead("2\n0 0 0 0 1 1 1\n1 1 0 0 1 1 0\n");
  EXPECT_EQ(no_header.report.Count(repair_kind::kHeaderRepaired), 1u);
  EXPECT_EQ(no_header.skeleton.LinkCount(), 1u);
  // Extra spaces in the standard header are not a typo.
  EXPECT_EQ(MustRead("ID  Cx Cy Cz RADIUS #NEIGHBORS   NEIGHBORS_LIST  \n1\n0 0 0 0 1 0\n")
                .report.Find(repair_kind::kHeaderRepaired),
            nullptr);
}

TEST(ReadSkelTest, KeepsSparseIds) {
  std::string text = std::string(kHeader) +
                     "3\n"
                     "1000 0 0 0 1 1 7\n"
                     "7 1 0 0 1 2 1000 123456789012\n"
                     "123456789012 2 0 0 1 1 7\n";
  ImportResult r = MustRead(text);
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{1000}, NodeId{7}));
  EXPECT_TRUE(r.skeleton.HasLink(NodeId{7}, NodeId{123456789012}));
  EXPECT_EQ(r.skeleton.next_id(), NodeId{123456789013});
}

TEST(ReadSkelTest, KeepsAndReportsValenceZeroNodes) {
  std::string text =
      std::string(kHeader) + "4\n0 0 0 0 1 1 1\n1 1 0 0 1 1 0\n5 9 9 9 1 0\n6 8 8 8 1 0\n";
  ImportResult r = MustRead(text);
  EXPECT_EQ(r.skeleton.NodeCount(), 4u);
  const Repair* iso = r.report.Find(repair_kind::kIsolatedNodes);
  ASSERT_NE(iso, nullptr);
  EXPECT_EQ(iso->count, 2u);
  EXPECT_EQ(iso->nodes, (std::vector<NodeId>{NodeId{5}, NodeId{6}}));
  EXPECT_EQ(r.report.components, 3u);
}

TEST(ReadSkelTest, IgnoresTrailingSpacesTabsAndCarriageReturns) {
  std::string text =
      "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST \r\n2 \r\n"
      "0 0 0 0 1 1 1 \t\r\n1 1 0 0 1 1 0   \r\n\r\n\n";
  ImportResult r = MustRead(text);
  EXPECT_EQ(r.skeleton.LinkCount(), 1u);
  EXPECT_TRUE(r.report.repairs.size() == 1) << r.report.Summary();  // only LINKS_LISTED_TWICE
}

TEST(ReadSkelTest, RepairsOneSidedDuplicateSelfAndMissingLinks) {
  std::string text = std::string(kHeader) +
                     "4\n"
                     "0 0 0 0 1 3 1 1 0\n"  // 1 twice (duplicate), 0 (self-link)
                     "1 1 0 0 1 2 0 9\n"    // 9 does not exist
                     "2 2 0 0 1 1 1\n"      // 2-1 listed only here (one-sided)
                     "3 3 0 0 1 0\n";
  ImportResult r = MustRead(text);
  EXPECT_EQ(r.skeleton, Build({{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}, {2, 2, 0, 0, 1}, {3, 3, 0, 0, 1}},
                              {{0, 1}, {1, 2}}));
  EXPECT_EQ(r.report.Count(repair_kind::kDuplicateLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kSelfLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kMissingNodeLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kOneSidedLinks), 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kMissingNodeLinks)->lines, std::vector<std::int64_t>{4});
  EXPECT_EQ(r.report.Find(repair_kind::kSelfLinks)->lines, std::vector<std::int64_t>{3});
  EXPECT_EQ(r.report.Find(repair_kind::kOneSidedLinks)->lines, std::vector<std::int64_t>{5});
}

TEST(ReadSkelTest, RefusesMalformedInputWithLineNumbers) {
  const std::string h = kHeader;
  ExpectInvalidAt("", 1, "EMPTY_FILE");
  ExpectInvalidAt(" \n\n\t\n", 1, "EMPTY_FILE");
  ExpectInvalidAt(h, 1, "TRUNCATED");
  ExpectInvalidAt(h + "x\n", 2, "PARSE_ERROR");
  ExpectInvalidAt(h + "-3\n", 2, "PARSE_ERROR");
  ExpectInvalidAt(h + "2 5\n", 2, "PARSE_ERROR");
  ExpectInvalidAt(h + "2\n0 0 0 0 1 0\n", 3, "TRUNCATED");                    // fewer records
  ExpectInvalidAt(h + "1\n0 0 0 0 1 0\n1 0 0 0 1 0\n", 4, "COUNT_MISMATCH");  // more records
  ExpectInvalidAt(h + "1\n0 0 0 0 1 2 1\n", 3, "COUNT_MISMATCH");             // valence > listed
  ExpectInvalidAt(h + "1\n0 0 0 0 1 0 4\n", 3, "COUNT_MISMATCH");             // valence < listed
  ExpectInvalidAt(h + "1\n0 nan 0 0 1 0\n", 3, "NON_FINITE");
  ExpectInvalidAt(h + "1\n0 0 inf 0 1 0\n", 3, "NON_FINITE");
  ExpectInvalidAt(h + "1\n0 0 0 1e999 1 0\n", 3, "NON_FINITE");
  ExpectInvalidAt(h + "1\n0 0 0 0 -0.5 0\n", 3, "NEGATIVE_RADIUS");
  ExpectInvalidAt(h + "1\n0 0 0 0 nan 0\n", 3, "NON_FINITE");
  ExpectInvalidAt(h + "1\n0 0 0\n", 3, "PARSE_ERROR");  // truncated record
  ExpectInvalidAt(h + "1\n0 0,5 0 0 1 0\n", 3, "PARSE_ERROR");
  ExpectInvalidAt(h + "2\n0 0 0 0 1 0\n\n0 1 1 1 1 0\n", 5, "DUPLICATE_ID");
  ExpectInvalidAt(h + "1\n-4 0 0 0 1 0\n", 3, "PARSE_ERROR");
  ExpectInvalidAt(h + "1\n0 0 0 0 1 1 x\n", 3, "PARSE_ERROR");
  ExpectInvalidAt("1.5 2 3\n", 1, "PARSE_ERROR");
  ExpectInvalidAt(std::string("\x7f\x45LF\x02\x01\x01\0\0\0", 10) + "\n\x01\x02garbage", 2,
                  "PARSE_ERROR");
}

TEST(ReadSkelTest, HugeDeclaredCountDoesNotAllocate) {
  ExpectInvalidAt(std::string(kHeader) + "999999999999999\n0 0 0 0 1 0\n", 3, "TRUNCATED");
}

TEST(SkelRoundTripTest, KeepsIdsRadiiFlagsAndNextIdOfEveryTestSkeleton) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    std::string text = WriteSkel(original, &report);
    EXPECT_TRUE(report.lost.empty()) << name << ": " << report.Summary();
    EXPECT_EQ(report.nodes, original.NodeCount());
    ImportResult back = MustRead(text);
    EXPECT_EQ(back.skeleton, original) << name << "\n"
                                       << Skeleton::Describe(original, back.skeleton);
    EXPECT_EQ(back.skeleton.next_id(), original.next_id()) << name;
    EXPECT_EQ(back.report.Find(repair_kind::kHeaderRepaired), nullptr) << name;
    // The writer lists each link from both ends and nothing else needs repair.
    for (const Repair& rep : back.report.repairs)
      EXPECT_TRUE(rep.kind == repair_kind::kLinksListedTwice ||
                  rep.kind == repair_kind::kIsolatedNodes || rep.kind == repair_kind::kZeroRadii)
          << name << ": " << back.report.Summary();
  }
}

// Regression (docs/architecture.md, "The original tool's defects"): the original
// tool wrote a wrong node count (nodes were lost on reload) and did not save
// articulation flags.
TEST(SkelRoundTripTest, RegressionCountAndArticulationsAfterDeletions) {
  Skeleton s = testing::MakeHuman();  // articulations at 4, 7, 12, 15
  // Delete a hand and a foot: ids become sparse, next_id stays 17.
  ASSERT_OK(s.RemoveLink(NodeId{4}, NodeId{5}));
  s.RemoveNode(NodeId{5});
  ASSERT_OK(s.RemoveLink(NodeId{15}, NodeId{16}));
  s.RemoveNode(NodeId{16});
  // 4 and 15 are leaves now: the flags must go (a flag only lives on joints).
  Node n4 = s.Get(NodeId{4});
  n4.articulation = false;
  s.SetNode(n4);
  Node n15 = s.Get(NodeId{15});
  n15.articulation = false;
  s.SetNode(n15);
  ASSERT_OK(Validate(s));
  // An isolated node with a high id.
  Node isolated;
  isolated.id = NodeId{40};
  isolated.position = Vec3(5, 5, 5);
  isolated.radius = 0.1;
  ASSERT_OK(s.AddNode(isolated));

  std::string text = WriteSkel(s);
  // Line 2 is the true count.
  std::size_t l1 = text.find('\n');
  std::size_t l2 = text.find('\n', l1 + 1);
  EXPECT_EQ(text.substr(l1 + 1, l2 - l1 - 1), std::to_string(s.NodeCount()));
  ImportResult back = MustRead(text);
  EXPECT_EQ(back.skeleton, s) << Skeleton::Describe(s, back.skeleton);
  EXPECT_EQ(back.report.nodes, 16u);
  EXPECT_EQ(CountKinds(back.skeleton).articulation, 2u);
  EXPECT_TRUE(back.skeleton.Get(NodeId{7}).articulation);
  EXPECT_TRUE(back.skeleton.Get(NodeId{12}).articulation);
  EXPECT_EQ(back.skeleton.next_id(), NodeId{41});
}

TEST(SkelRoundTripTest, KeepsNextIdAboveLargestId) {
  Skeleton s = testing::MakeChain(3);
  s.ReserveIdsBelow(NodeId{100});
  std::string text = WriteSkel(s);
  EXPECT_NE(text.find("\nNEXT_ID 100\n"), std::string::npos) << text;
  EXPECT_EQ(MustRead(text).skeleton.next_id(), NodeId{100});
}

TEST(SkelRoundTripTest, NumbersRoundTripExactly) {
  Skeleton s =
      Build({{0, 0.1, 1.0 / 3.0, -2.5e-310, 1e-300}, {1, 1e300, -0.0, 123456.789, 0}}, {{0, 1}});
  EXPECT_EQ(MustRead(WriteSkel(s)).skeleton, s);
}

TEST(ReadSkelTest, ExtensionLinesAreCheckedAndFlagsOnNonJointsCleared) {
  std::string base = std::string(kHeader) + "3\n0 0 0 0 1 1 1\n1 1 0 0 1 2 0 2\n2 2 0 0 1 1 1\n";
  ImportResult r = MustRead(base + "ARTICULATIONS 2 1 2\n");
  EXPECT_TRUE(r.skeleton.Get(NodeId{1}).articulation);
  EXPECT_FALSE(r.skeleton.Get(NodeId{2}).articulation);
  EXPECT_EQ(r.report.Count(repair_kind::kArticulationCleared), 1u);
  ExpectInvalidAt(base + "ARTICULATIONS 3 1 2\n", 6, "COUNT_MISMATCH");
  ExpectInvalidAt(base + "NEXT_ID x\n", 6, "PARSE_ERROR");
  ImportResult low = MustRead(base + "NEXT_ID 1\n");
  EXPECT_EQ(low.skeleton.next_id(), NodeId{3});
  EXPECT_EQ(low.report.Count(repair_kind::kNextIdRaised), 1u);
}

TEST(SkelRoundTripTest, KeepsTypesTagsLocksAndHeaderOfEveryTestSkeleton) {
  for (const auto& [name, plain] : testing::AllTestSkeletons()) {
    Skeleton original = testing::Annotated(plain);
    ExportReport report;
    std::string text = WriteSkel(original, &report);
    EXPECT_TRUE(report.lost.empty()) << name << ": " << report.Summary();
    ImportResult back = MustRead(text);
    EXPECT_EQ(back.skeleton, original) << name << "\n"
                                       << Skeleton::Describe(original, back.skeleton);
    testing::ExpectSameAnnotations(original, back.skeleton, name);
    EXPECT_EQ(back.skeleton.header(), original.header()) << name;
    EXPECT_EQ(back.skeleton.next_id(), original.next_id()) << name;
    for (const Repair& rep : back.report.repairs)
      EXPECT_TRUE(rep.kind == repair_kind::kLinksListedTwice ||
                  rep.kind == repair_kind::kIsolatedNodes || rep.kind == repair_kind::kZeroRadii)
          << name << ": " << back.report.Summary();
    EXPECT_EQ(WriteSkel(back.skeleton), text) << name;
  }
}

TEST(SkelRoundTripTest, AnnotationLinesAfterTheRecords) {
  Skeleton s = testing::MakeChain(3);
  for (std::uint64_t id : {0, 1, 2}) {
    Node n = s.Get(NodeId{id});
    n.type = id == 1 ? 0 : 3;
    n.locked = id == 2;
    if (id != 1) n.tags = TagSet{"to check", "100%"};
    if (id == 2) n.tags.insert("caf\xC3\xA9");
    s.SetNode(n);
  }
  s.set_header(" one\n\n two  ");
  std::string text = WriteSkel(s);
  const std::string records = std::string(kHeader) +
                              "3\n"
                              "0 0 0 0 0.25 1 1\n"
                              "1 1 0 0 0.25 2 0 2\n"
                              "2 2 0 0 0.25 1 1\n";
  EXPECT_EQ(text, records +
                      "TYPE 3 2 0 2\n"
                      "TAG 100%25 2 0 2\n"
                      "TAG caf\xC3\xA9 1 2\n"
                      "TAG to%20check 2 0 2\n"
                      "LOCKED 1 2\n"
                      "HEADER  one\n"
                      "HEADER\n"
                      "HEADER  two  \n");
  ImportResult back = MustRead(text);
  EXPECT_EQ(back.skeleton, s) << Skeleton::Describe(s, back.skeleton);
  EXPECT_EQ(back.skeleton.header(), s.header());
  // Other readers stop after the records: the same file without these lines
  // is the same skeleton without its annotations.
  ImportResult bare = MustRead(records);
  EXPECT_EQ(bare.skeleton, testing::MakeChain(3));
}

TEST(ReadSkelTest, AnnotationLinesAreCheckedAndMissingNodesReported) {
  std::string base = std::string(kHeader) + "2\n0 0 0 0 1 1 1\n1 1 0 0 1 1 0\n";
  ImportResult r = MustRead(base +
                            "TYPE 2 1 0\n"
                            "TYPE 4 2 0 9\n"  // a later type wins; 9 is no node
                            "TAG a%2Fb%25 1 1\n"
                            "TAG a%2fb%25 1 1\n"  // the same tag: merged
                            "TAG x 1 7\n"
                            "LOCKED 2 1 8\r\n"
                            "HEADER \xFFx\r\n");
  EXPECT_EQ(r.skeleton.Get(NodeId{0}).type, 4u);
  EXPECT_EQ(r.skeleton.Get(NodeId{1}).type, 0u);
  EXPECT_EQ(r.skeleton.Get(NodeId{1}).tags, (TagSet{"a/b%"}));
  EXPECT_TRUE(r.skeleton.Get(NodeId{1}).locked);
  EXPECT_FALSE(r.skeleton.Get(NodeId{0}).locked);
  EXPECT_EQ(r.skeleton.header(), "\\xFFx");
  EXPECT_EQ(r.report.Count(repair_kind::kHeaderEscaped), 1u);
  const Repair* missing = r.report.Find(repair_kind::kMissingNodeAnnotations);
  ASSERT_NE(missing, nullptr);
  EXPECT_EQ(missing->count, 3u);
  EXPECT_EQ(missing->lines, (std::vector<std::int64_t>{6, 9, 10}));

  ExpectInvalidAt(base + "TYPE 2 2 0\n", 5, "COUNT_MISMATCH");
  ExpectInvalidAt(base + "TYPE 4294967296 1 0\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "TYPE -1 1 0\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "TYPE\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "LOCKED 1 x\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "TAG\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "TAG a%2 1 0\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "TAG a%zz 1 0\n", 5, "PARSE_ERROR");
  ExpectInvalidAt(base + "TAG %20padded 1 0\n", 5, "BAD_TAG");
  ExpectInvalidAt(base + "TAG a%09b 1 0\n", 5, "BAD_TAG");  // a tab
  ExpectInvalidAt(base + "TAG " + std::string(65, 'x') + " 1 0\n", 5, "BAD_TAG");
  std::string many;
  for (int i = 0; i < 33; ++i) many += "TAG t" + std::to_string(i) + " 1 0\n";
  ExpectInvalidAt(base + many, 37, "BAD_TAG");  // the 33rd tag of node 0
  // Annotation lines among the records: the count was wrong.
  ExpectInvalidAt(std::string(kHeader) + "2\n0 0 0 0 1 0\nTYPE 1 1 0\n", 4, "COUNT_MISMATCH");
  ExpectInvalidAt(std::string(kHeader) + "2\n0 0 0 0 1 0\nHEADER x\n", 4, "COUNT_MISMATCH");
}

TEST(ReadSkelTest, RefusesIdsThatLeaveNoRoomForNewNodes) {
  const std::string h = kHeader;
  testing::ExpectIdsExhaustedAt(ReadSkel, h + "1\n0 0 0 0 1 0\nNEXT_ID 9223372036854775807\n",
                                4);
  testing::ExpectIdsExhaustedAt(ReadSkel, h + "1\n0 0 0 0 1 0\nNEXT_ID 4611686018427387905\n",
                                4);
  testing::ExpectIdsExhaustedAt(ReadSkel, h + "2\n0 0 0 0 1 0\n4611686018427387904 0 0 0 1 0\n",
                                4);
  ImportResult top = MustRead(h + "1\n4611686018427387903 0 0 0 1 0\n");
  EXPECT_EQ(top.skeleton.next_id(), NodeId{kNodeIdLimit});
}

}  // namespace
}  // namespace skeletonlab
