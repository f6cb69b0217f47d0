#include "skeletonlab/io/swc_format.h"

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/io/io_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/graph/validate.h"
#include "skeletonlab/io/file.h"
#include "skeletonlab/text/utf8.h"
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

// `s` with the types of `types` (id, type).
Skeleton WithTypes(Skeleton s, const std::vector<std::pair<std::uint64_t, std::uint32_t>>& types) {
  for (auto [id, type] : types) {
    Node n = s.Get(NodeId{id});
    n.type = type;
    s.SetNode(n);
  }
  return s;
}

TEST(ReadSwcTest, ReadsSamplesWithTypesAndTheHeaderKeepingIds) {
  ImportResult r = MustRead(
      "# a comment\n"
      "#another\n"
      "\n"
      "  #  indented, after a blank line\r\n"
      "1 1 0 0 0 2 -1\n"
      "2 3 1 0 0 0.5 1  # inline comment\n"
      "\n"
      "# a comment between samples\n"
      "3 3 2 0 0 0.25 2\n");
  EXPECT_EQ(r.skeleton, WithTypes(Build({{1, 0, 0, 0, 2}, {2, 1, 0, 0, 0.5}, {3, 2, 0, 0, 0.25}},
                                        {{1, 2}, {2, 3}}),
                                  {{1, 1}, {2, 3}, {3, 3}}));
  EXPECT_EQ(r.skeleton.header(), " a comment\nanother\n  indented, after a blank line");
  EXPECT_EQ(r.report.format, SkeletonFormat::kSwc);
  EXPECT_EQ(r.report.components, 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kIgnoredFields), nullptr);
  EXPECT_EQ(r.report.Find(repair_kind::kSeveralRoots), nullptr);
  const Repair* dropped = r.report.Find(repair_kind::kCommentsDropped);
  ASSERT_NE(dropped, nullptr);
  EXPECT_EQ(dropped->count, 2u);
  EXPECT_EQ(dropped->lines, (std::vector<std::int64_t>{6, 8}));
}

TEST(ReadSwcTest, TypesOutOfRangeAreClearedAndReported) {
  ImportResult r =
      MustRead("1 -1 0 0 0 1 -1\n2 4294967295 1 0 0 1 1\n3 4294967296 2 0 0 1 2\n4 7 3 0 0 1 3\n");
  EXPECT_EQ(r.skeleton.Get(NodeId{1}).type, 0u);
  EXPECT_EQ(r.skeleton.Get(NodeId{2}).type, 4294967295u);
  EXPECT_EQ(r.skeleton.Get(NodeId{3}).type, 0u);
  EXPECT_EQ(r.skeleton.Get(NodeId{4}).type, 7u);
  const Repair* cleared = r.report.Find(repair_kind::kTypesCleared);
  ASSERT_NE(cleared, nullptr);
  EXPECT_EQ(cleared->count, 2u);
  EXPECT_EQ(cleared->lines, (std::vector<std::int64_t>{1, 3}));
  EXPECT_EQ(cleared->nodes, (std::vector<NodeId>{NodeId{1}, NodeId{3}}));
}

TEST(ReadSwcTest, RepeatedIdsWithAnotherTypeAreKeptWithTheirType) {
  ImportResult r = MustRead("1 1 0 0 0 1 -1\n2 3 1 0 0 1 1\n2 4 1 0 0 1 1\n");
  ASSERT_EQ(r.skeleton.NodeCount(), 3u);
  EXPECT_EQ(r.skeleton.Get(NodeId{2}).type, 3u);
  EXPECT_EQ(r.skeleton.Get(NodeId{3}).type, 4u);  // kept under a new id
}

TEST(ReadSwcTest, HeaderThatIsNotUtf8IsEscapedAndReported) {
  ImportResult r = MustRead("# caf\xE9\n# ok \xC3\xA9\n#\xFF\xFE\n1 0 0 0 0 1 -1\n");
  EXPECT_EQ(r.skeleton.header(), " caf\\xE9\n ok \xC3\xA9\n\\xFF\\xFE");
  const Repair* escaped = r.report.Find(repair_kind::kHeaderEscaped);
  ASSERT_NE(escaped, nullptr);
  EXPECT_EQ(escaped->count, 2u);
  EXPECT_EQ(escaped->lines, (std::vector<std::int64_t>{1, 3}));
}

TEST(ReadSwcTest, HeaderIsCutAtItsLimitAtACharacterBoundaryAndReported) {
  // 1200 comment lines of 63 'x' and a two-byte character: 66 bytes each with
  // its line break, so 992 whole lines (65 471 bytes) fit, and the 64 bytes of
  // room left would end inside the character of line 993: 63 bytes are kept.
  const std::string text_of_line = std::string(63, 'x') + "\xC3\xA9";
  std::string text;
  for (int i = 0; i < 1200; ++i) text += "#" + text_of_line + "\n";
  text += "1 0 0 0 0 1 -1\n";
  ImportResult r = MustRead(text);
  const std::string& header = r.skeleton.header();
  EXPECT_EQ(header.size(), 992u * 66u + 63u);
  EXPECT_LE(header.size(), kMaxHeaderBytes);
  EXPECT_TRUE(IsValidUtf8(header));
  EXPECT_EQ(header.substr(0, 66), text_of_line + "\n");
  EXPECT_EQ(header.substr(header.size() - 64), "\n" + std::string(63, 'x'));
  const Repair* cut = r.report.Find(repair_kind::kHeaderCut);
  ASSERT_NE(cut, nullptr);
  EXPECT_EQ(cut->count, 1200u - 992u);
  ASSERT_FALSE(cut->lines.empty());
  EXPECT_EQ(cut->lines[0], 993);
  EXPECT_EQ(r.skeleton.NodeCount(), 1u);
  // A header under the limit is not reported.
  EXPECT_EQ(MustRead("# short\n1 0 0 0 0 1 -1\n").report.Find(repair_kind::kHeaderCut), nullptr);
}

TEST(ReadSwcTest, CommentsOnlyGiveAnEmptySkeletonWithItsHeader) {
  ImportResult r = MustRead("# only\n# comments\n");
  EXPECT_TRUE(r.skeleton.empty());
  EXPECT_EQ(r.skeleton.header(), " only\n comments");
  EXPECT_EQ(r.report.Count(repair_kind::kEmpty), 1u);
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

TEST(SwcRoundTripTest, HeaderAndTypesComeBackAndTheWritersLinesAreLeftOut) {
  Skeleton s = WithTypes(testing::MakeChain(3), {{0, 1}, {2, 4294967295u}});
  s.set_header(" first\n\n  third # with a hash\nfourth\t");
  std::string text = WriteSwc(s);
  EXPECT_EQ(text.rfind("# first\n#\n#  third # with a hash\n#fourth\t\n"
                       "# SWC written by SkeletonLab: 3 samples\n"
                       "# id type x y z radius parent\n"
                       "0 1 0 0 0 0.25 -1\n",
                       0),
            0u)
      << text;
  ImportResult back = MustRead(text);
  EXPECT_EQ(back.skeleton, s) << Skeleton::Describe(s, back.skeleton);
  EXPECT_EQ(back.skeleton.header(), s.header());
  EXPECT_EQ(back.report.Find(repair_kind::kCommentsDropped), nullptr);
  // Written again, the text is the same: the writer's own lines do not pile up.
  EXPECT_EQ(WriteSwc(back.skeleton), text);
  // Without a header, a write and a read give no header.
  EXPECT_EQ(MustRead(WriteSwc(testing::MakeChain(2))).skeleton.header(), "");
  // The writer's column line is left out only right after its mark.
  EXPECT_EQ(MustRead("# id type x y z radius parent\n1 0 0 0 0 1 -1\n").skeleton.header(),
            " id type x y z radius parent");
}

TEST(SwcRoundTripTest, ReportsTagsAndLocksAsLostButNotTypes) {
  Skeleton s = testing::Annotated(testing::MakeHuman());
  ExportReport report;
  ImportResult back = MustRead(WriteSwc(s, &report));
  EXPECT_FALSE(report.Lost("types"));
  EXPECT_FALSE(report.Lost("header"));
  EXPECT_TRUE(report.Lost("tags")) << report.Summary();
  EXPECT_TRUE(report.Lost("locks")) << report.Summary();
  std::map<std::string, std::size_t> counts = testing::LostCounts(report);
  EXPECT_EQ(counts["tags"], 6u) << report.Summary();  // nodes 0, 2, 6, 10, 14, 16
  EXPECT_EQ(counts["locks"], 2u) << report.Summary();
  EXPECT_EQ(back.skeleton.header(), s.header());
  s.ForEachNode([&](const Node& n) {
    const Node& b = back.skeleton.Get(n.id);
    EXPECT_EQ(b.type, n.type) << Value(n.id);
    EXPECT_TRUE(b.tags.empty());
    EXPECT_FALSE(b.locked);
  });
  ExportReport plain;
  WriteSwc(testing::MakeChain(3), &plain);
  EXPECT_TRUE(plain.lost.empty()) << plain.Summary();
}

// The data lines of an SWC text by sample id: type, x, y, z, radius, parent.
std::map<std::int64_t, std::array<double, 6>> SwcSamples(std::string_view text) {
  std::map<std::int64_t, std::array<double, 6>> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream in(line);
    std::int64_t id;
    std::array<double, 6> v;
    in >> id;
    for (double& x : v) in >> x;
    EXPECT_FALSE(in.fail()) << line;
    EXPECT_TRUE(out.emplace(id, v).second) << "sample " << id << " twice";
  }
  return out;
}

// The `#` lines of an SWC text before its first sample.
std::vector<std::string> SwcHeaderLines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty()) continue;
    if (line[0] != '#') break;
    out.emplace_back(line);
  }
  return out;
}

TEST(SwcRoundTripTest, RealNeuronComesBackSampleForSampleWithItsHeader) {
  StatusOr<std::string> original = ReadTextFile(testing::TestDataPath("skeletons/neuron.swc"));
  ASSERT_OK(original);
  ImportResult first = MustRead(*original);
  const Skeleton& s = first.skeleton;
  ASSERT_EQ(s.NodeCount(), 847u);
  // Soma samples (type 1), axon (2), basal (3) and apical (4) dendrites.
  std::map<std::uint32_t, std::size_t> types;
  s.ForEachNode([&](const Node& n) { ++types[n.type]; });
  EXPECT_EQ(types.size(), 4u);
  EXPECT_EQ(types[1], 3u);
  EXPECT_GT(types[2], 0u);
  EXPECT_GT(types[3], 0u);
  EXPECT_GT(types[4], 0u);
  EXPECT_EQ(first.report.Find(repair_kind::kIgnoredFields), nullptr);
  // The header: the comment lines before the first sample, without their '#'.
  std::vector<std::string> header_lines = SwcHeaderLines(*original);
  ASSERT_EQ(header_lines.size(), 30u);
  EXPECT_EQ(s.header().rfind(" Copyright (c) 2015, Ecole Polytechnique Federale de Lausanne", 0),
            0u)
      << s.header();
  std::string expected_header;
  for (const std::string& l : header_lines)
    expected_header += (expected_header.empty() ? "" : "\n") + l.substr(1);
  EXPECT_EQ(s.header(), expected_header);

  ExportReport report;
  std::string text = WriteSwc(s, &report);
  EXPECT_TRUE(report.lost.empty()) << report.Summary();
  ImportResult second = MustRead(text);
  EXPECT_EQ(second.skeleton, s) << Skeleton::Describe(s, second.skeleton);
  EXPECT_EQ(second.skeleton.header(), s.header());
  EXPECT_EQ(second.skeleton.next_id(), s.next_id());
  // Sample for sample: id, type, x, y, z, radius and parent, read as numbers,
  // are those of the original file.
  std::map<std::int64_t, std::array<double, 6>> before = SwcSamples(*original);
  std::map<std::int64_t, std::array<double, 6>> after = SwcSamples(text);
  ASSERT_EQ(before.size(), 847u);
  EXPECT_EQ(after, before);
  // The exported text opens with the original's comment lines, as they were.
  std::vector<std::string> written = SwcHeaderLines(text);
  ASSERT_EQ(written.size(), header_lines.size() + 2);
  written.resize(header_lines.size());
  EXPECT_EQ(written, header_lines);
  // A second export is the same text.
  EXPECT_EQ(WriteSwc(second.skeleton), text);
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
    // SWC keeps types, not tags or locks.
    if (loops == 0 && CountKinds(original).articulation == 0 && !testing::HasAnnotations(original, false)) {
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
