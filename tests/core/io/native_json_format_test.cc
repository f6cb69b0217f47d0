#include "skeletonlab/io/native_json_format.h"

#include <gtest/gtest.h>

#include "core/io/io_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/real_skeletons.h"
#include "testing/test_skeletons.h"

namespace skeletonlab {
namespace {

using testing::Build;
using testing::ExpectInvalidAt;
using testing::MustRead;

ImportResult Json(std::string_view text) { return MustRead(ReadNativeJson, text); }
void JsonInvalid(std::string_view text, std::int64_t line, std::string_view reason) {
  ExpectInvalidAt(ReadNativeJson, text, line, reason);
}

TEST(NativeJsonRoundTripTest, LosesNothingForEveryTestSkeleton) {
  for (const auto& [name, original] : testing::AllTestSkeletons()) {
    ExportReport report;
    std::string text = WriteNativeJson(original, nullptr, &report);
    EXPECT_TRUE(report.lost.empty()) << report.Summary();
    ImportResult back = Json(text);
    EXPECT_EQ(back.skeleton, original) << name << Skeleton::Describe(original, back.skeleton);
    EXPECT_EQ(back.skeleton.next_id(), original.next_id()) << name;
    EXPECT_EQ(CountKinds(back.skeleton).articulation, CountKinds(original).articulation) << name;
    for (const Repair& r : back.report.repairs)
      EXPECT_TRUE(r.kind == repair_kind::kIsolatedNodes || r.kind == repair_kind::kZeroRadii)
          << name << ": " << back.report.Summary();
  }
}

TEST(NativeJsonRoundTripTest, KeepsTypesTagsLocksAndHeader) {
  for (const auto& [name, plain] : testing::AllTestSkeletons()) {
    Skeleton original = testing::Annotated(plain);
    ExportReport report;
    std::string text = WriteNativeJson(original, nullptr, &report);
    EXPECT_TRUE(report.lost.empty()) << report.Summary();
    ImportResult back = Json(text);
    EXPECT_EQ(back.skeleton, original) << name << Skeleton::Describe(original, back.skeleton);
    testing::ExpectSameAnnotations(original, back.skeleton, name);
    EXPECT_EQ(back.skeleton.header(), original.header()) << name;
    EXPECT_EQ(back.skeleton.next_id(), original.next_id()) << name;
    EXPECT_EQ(WriteNativeJson(back.skeleton), text) << name;
  }
  // Defaults are not written: a plain skeleton's text has no annotation members.
  std::string plain = WriteNativeJson(testing::MakeHuman());
  for (const char* member : {"\"type\"", "\"tags\"", "\"locked\"", "\"header\""})
    EXPECT_EQ(plain.find(member), std::string::npos) << member;
}

TEST(ReadNativeJsonTest, ReadsAnnotationsInAnyFormAndMergesRepeatedTags) {
  ImportResult r = Json(
      "{\"format\":\"skeletonlab\",\"header\":\"a\\nb \\u00e9\",\"nodes\":[\n"
      // The canonical form, with a type and a lock (the reader's fast path).
      "{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":1,\"articulation\":false,\"type\":1,"
      "\"locked\":true},\n"
      // Explicit defaults.
      "{\"id\":1,\"x\":1,\"y\":0,\"z\":0,\"r\":1,\"type\":0,\"locked\":false,\"tags\":[]},\n"
      // Any order, escapes, repeats.
      "{\"tags\":[\"z last\",\"caf\\u00e9\",\"z last\"],\"locked\":true,\"type\":4294967295,"
      "\"id\":2,\"x\":2,\"y\":0,\"z\":0,\"r\":1}],\n"
      "\"links\":[[0,1],[1,2]]}");
  EXPECT_EQ(r.skeleton.header(), "a\nb \xC3\xA9");
  const Node& n0 = r.skeleton.Get(NodeId{0});
  EXPECT_EQ(n0.type, 1u);
  EXPECT_TRUE(n0.locked);
  EXPECT_TRUE(n0.tags.empty());
  const Node& n1 = r.skeleton.Get(NodeId{1});
  EXPECT_EQ(n1.type, 0u);
  EXPECT_FALSE(n1.locked);
  EXPECT_TRUE(n1.tags.empty());
  const Node& n2 = r.skeleton.Get(NodeId{2});
  EXPECT_EQ(n2.type, 4294967295u);
  EXPECT_TRUE(n2.locked);
  EXPECT_EQ(n2.tags, (TagSet{"caf\xC3\xA9", "z last"}));
  EXPECT_EQ(r.report.Find(repair_kind::kIgnoredFields), nullptr);
}

TEST(ReadNativeJsonTest, RefusesBadTagsAndTypesWithLineNumbers) {
  const std::string head = "{\"format\":\"skeletonlab\",\n\"nodes\":[\n";
  auto node = [](const std::string& members) {
    return "{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":1," + members + "}]}";
  };
  JsonInvalid(head + node("\"tags\":[\" padded\"]"), 3, "BAD_TAG");
  JsonInvalid(head + node("\"tags\":[\"\"]"), 3, "BAD_TAG");
  JsonInvalid(head + node("\"tags\":[\"ok\",\n\"tab\\there\"]"), 4, "BAD_TAG");
  JsonInvalid(head + node("\"tags\":[\"" + std::string(65, 'x') + "\"]"), 3, "BAD_TAG");
  JsonInvalid(head + node("\"tags\":[\"caf\xE9\"]"), 3, "BAD_TAG");  // not UTF-8
  std::string many = "\"tags\":[";
  for (int i = 0; i < 33; ++i) many += (i ? ",\"t" : "\"t") + std::to_string(i) + "\"";
  JsonInvalid(head + node(many + "]"), 3, "BAD_TAG");
  JsonInvalid(head + node("\"tags\":\"ends\""), 3, "PARSE_ERROR");
  JsonInvalid(head + node("\"tags\":[1]"), 3, "PARSE_ERROR");
  JsonInvalid(head + node("\"type\":4294967296"), 3, "PARSE_ERROR");
  JsonInvalid(head + node("\"type\":-1"), 3, "PARSE_ERROR");
  JsonInvalid(head + node("\"type\":1.5"), 3, "PARSE_ERROR");
  JsonInvalid(head + node("\"locked\":1"), 3, "PARSE_ERROR");
  // 32 distinct tags are fine, and repeats do not count.
  std::string thirty_two = "\"tags\":[\"t0\"";
  for (int i = 0; i < 32; ++i) thirty_two += ",\"t" + std::to_string(i) + "\"";
  EXPECT_EQ(Json(head + node(thirty_two + "]")).skeleton.Get(NodeId{0}).tags.size(), 32u);
}

TEST(ReadNativeJsonTest, HeaderMustBeUtf8AndIsCutAtItsLimit) {
  JsonInvalid("{\"format\":\"skeletonlab\",\n\"header\":\"caf\xE9\",\"nodes\":[]}", 2, "BAD_UTF8");
  std::string long_header;
  for (int i = 0; i < 2000; ++i) long_header += std::string(40, 'h') + "\\n";
  ImportResult r =
      Json("{\"format\":\"skeletonlab\",\"nodes\":[],\n\"header\":\"" + long_header + "\"}");
  EXPECT_EQ(r.skeleton.header().size(), kMaxHeaderBytes);
  const Repair* cut = r.report.Find(repair_kind::kHeaderCut);
  ASSERT_NE(cut, nullptr);
  EXPECT_EQ(cut->lines, std::vector<std::int64_t>{2});
  EXPECT_GT(cut->count, 0u);
}

TEST(NativeJsonRoundTripTest, KeepsNextIdNameAndComments) {
  Skeleton s = testing::MakeHuman();
  s.ReserveIdsBelow(NodeId{1000});
  DocumentExtras extras;
  extras.name = "human \"v2\" \xc3\xa9\n\ttab";
  DocumentComment node_comment;
  node_comment.id = 1;
  node_comment.author = "ann";
  node_comment.text = "elbow too low \\ check\x01";
  node_comment.anchor = DocumentComment::Anchor::kNode;
  node_comment.node = NodeId{4};
  node_comment.position = Vec3(-2, 5, 0.1);
  node_comment.time_ms = 1700000000123;
  DocumentComment branch_comment;
  branch_comment.id = 2;
  branch_comment.author = "bob";
  branch_comment.text = "spurious?";
  branch_comment.resolved = true;
  branch_comment.anchor = DocumentComment::Anchor::kBranch;
  branch_comment.branch = MakeLink(NodeId{10}, NodeId{11});
  branch_comment.time_ms = -5;
  branch_comment.update_time_ms = 1700000000999;
  branch_comment.revision = 7;
  branch_comment.resolved_by = "cy";
  branch_comment.resolved_time_ms = 1700000000500;
  DocumentComment doc_comment;
  doc_comment.id = 3;
  doc_comment.text = "";
  DocumentComment reply;
  reply.id = 4;
  reply.author = "cy";
  reply.text = "a reply, orphaned with its thread";
  reply.anchor = DocumentComment::Anchor::kNode;
  reply.node = NodeId{4};
  reply.reply_to = 1;
  reply.orphaned = true;
  extras.comments = {node_comment, branch_comment, doc_comment, reply};
  extras.reviews = {{"ann", NodeId{4}, 3, 1700000000001, 0, ""},
                    {"bob", NodeId{5}, 2, 1700000000002, 6, "ann \"x\""}};

  ImportResult back = Json(WriteNativeJson(s, &extras));
  EXPECT_EQ(back.skeleton, s);
  EXPECT_EQ(back.skeleton.next_id(), NodeId{1000});
  EXPECT_EQ(back.extras.name, extras.name);
  ASSERT_EQ(back.extras.comments.size(), 4u);
  EXPECT_EQ(back.extras.comments[0], node_comment);
  EXPECT_EQ(back.extras.comments[1], branch_comment);
  EXPECT_EQ(back.extras.comments[2], doc_comment);
  EXPECT_EQ(back.extras.comments[3], reply);
  EXPECT_EQ(back.extras.reviews, extras.reviews);
  // Without marks the file has no "reviews" member, as before marks existed.
  extras.reviews.clear();
  EXPECT_EQ(WriteNativeJson(s, &extras).find("\"reviews\""), std::string::npos);
  // A mark needs its user and node.
  EXPECT_FALSE(ReadNativeJson("{\"nodes\":[],\"links\":[],\"reviews\":[{\"node\":1}]}").ok());
}

TEST(ReadNativeJsonTest, AcceptsAnyMemberOrderEscapesAndUnknownMembers) {
  ImportResult r = Json(
      "{\"links\":[[2,1]],\"nodes\":[{\"r\":0.5,\"z\":3,\"y\":2,\"x\":1,\"id\":1,\"color\":[1,2]},"
      "{\"id\":2,\"x\":-1e2,\"y\":0,\"z\":0,\"r\":0}],\n\"extra\":{\"a\":[true,null,"
      "\"\\u00e9\\ud83d\\ude00\"]},"
      "\"format\":\"skeletonlab\",\"name\":\"caf\\u00e9\"}");
  EXPECT_EQ(r.skeleton, Build({{1, 1, 2, 3, 0.5}, {2, -100, 0, 0, 0}}, {{1, 2}}));
  EXPECT_EQ(r.extras.name, "caf\xc3\xa9");
  EXPECT_EQ(r.report.Count(repair_kind::kIgnoredFields), 2u);
  EXPECT_EQ(r.skeleton.next_id(), NodeId{3});
}

TEST(ReadNativeJsonTest, RepairsLinksFlagsAndNextId) {
  ImportResult r = Json(
      "{\"format\":\"skeletonlab\",\"version\":1,\"next_id\":2,\n"
      "\"nodes\":[\n"
      "{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":1,\"articulation\":true},\n"
      "{\"id\":1,\"x\":1,\"y\":0,\"z\":0,\"r\":1,\"articulation\":true},\n"
      "{\"id\":2,\"x\":2,\"y\":0,\"z\":0,\"r\":1}],\n"
      "\"links\":[[0,1],[1,2],[2,1],[1,1],[1,9]]}");
  EXPECT_EQ(r.skeleton.LinkCount(), 2u);
  EXPECT_TRUE(r.skeleton.Get(NodeId{1}).articulation);
  EXPECT_FALSE(r.skeleton.Get(NodeId{0}).articulation);  // a leaf
  EXPECT_EQ(r.report.Count(repair_kind::kArticulationCleared), 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kArticulationCleared)->lines, std::vector<std::int64_t>{3});
  EXPECT_EQ(r.report.Count(repair_kind::kDuplicateLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kSelfLinks), 1u);
  EXPECT_EQ(r.report.Count(repair_kind::kMissingNodeLinks), 1u);
  EXPECT_EQ(r.report.Find(repair_kind::kMissingNodeLinks)->lines, std::vector<std::int64_t>{6});
  EXPECT_EQ(r.report.Count(repair_kind::kNextIdRaised), 1u);
  EXPECT_EQ(r.skeleton.next_id(), NodeId{3});
}

TEST(ReadNativeJsonTest, RefusesMalformedInputWithLineNumbers) {
  const std::string head = "{\"format\":\"skeletonlab\",\n\"nodes\":[\n";
  JsonInvalid("", 1, "EMPTY_FILE");
  JsonInvalid("{", 1, "PARSE_ERROR");
  JsonInvalid("[1,2]", 1, "PARSE_ERROR");
  JsonInvalid("{\"nodes\":[]}", 1, "PARSE_ERROR");  // no format
  JsonInvalid("{\"format\":\"geojson\",\"nodes\":[]}", 1, "PARSE_ERROR");
  JsonInvalid("{\"format\":\"skeletonlab\"}", 1, "PARSE_ERROR");  // no nodes
  JsonInvalid("{\"format\":\"skeletonlab\",\n\"version\":2,\"nodes\":[]}", 2,
              "UNSUPPORTED_VERSION");
  JsonInvalid(head + "{\"id\":0,\"x\":0,\"y\":0,\"z\":0}]}", 3, "PARSE_ERROR");  // no r
  JsonInvalid(head + "{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":-1}]}", 3, "NEGATIVE_RADIUS");
  JsonInvalid(head + "{\"id\":0,\"x\":1e999,\"y\":0,\"z\":0,\"r\":1}]}", 3, "NON_FINITE");
  JsonInvalid(head + "{\"id\":0,\"x\":NaN,\"y\":0,\"z\":0,\"r\":1}]}", 3, "PARSE_ERROR");
  JsonInvalid(head + "{\"id\":-1,\"x\":0,\"y\":0,\"z\":0,\"r\":1}]}", 3, "PARSE_ERROR");
  JsonInvalid(head +
                  "{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":1},\n{\"id\":0,\"x\":0,\"y\":0,\"z\":0,"
                  "\"r\":1}]}",
              4, "DUPLICATE_ID");
  JsonInvalid(head + "{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":1}\n\n", 5,
              "PARSE_ERROR");  // truncated
  // Found by fuzzing: the fast path read past the end after `{"id":`.
  JsonInvalid(head + "{\"id\":", 3, "PARSE_ERROR");
  JsonInvalid(head + "{\"id\":0,\"x\":01,\"y\":0,\"z\":0,\"r\":1}]}", 3, "PARSE_ERROR");
  JsonInvalid(head + "]}\n,", 4, "PARSE_ERROR");  // trailing text
  JsonInvalid(head + "],\"links\":[[0]]}", 3, "PARSE_ERROR");
  JsonInvalid(head + "],\"name\":\"a\nb\"}", 3, "PARSE_ERROR");     // raw newline
  JsonInvalid(head + "],\"name\":\"\\ud800\"}", 3, "PARSE_ERROR");  // lone surrogate
  JsonInvalid(std::string(200, '['), 1, "PARSE_ERROR");
  JsonInvalid("{\"format\":\"skeletonlab\",\"nodes\":[],\"x\":" + std::string(200, '[') +
                  std::string(200, ']') + "}",
              1, "PARSE_ERROR");  // nesting deeper than the limit
}

TEST(ReadNativeJsonTest, RefusesIdsThatLeaveNoRoomForNewNodes) {
  auto doc = [](std::string next_id, std::string id) {
    return "{\"format\":\"skeletonlab\",\n\"next_id\":" + next_id +
           ",\n\"nodes\":[\n{\"id\":" + id + ",\"x\":0,\"y\":0,\"z\":0,\"r\":1}]}";
  };
  // The largest next id: its second new node used to wrap around onto node 0.
  testing::ExpectIdsExhaustedAt(ReadNativeJson, doc("18446744073709551615", "0"), 2);
  testing::ExpectIdsExhaustedAt(ReadNativeJson, doc("4611686018427387905", "0"), 2);
  testing::ExpectIdsExhaustedAt(ReadNativeJson, doc("5", "4611686018427387904"), 4);
  testing::ExpectIdsExhaustedAt(ReadNativeJson, doc("5", "18446744073709551615"), 4);
  // In the canonical one-line form too (the reader's fast path).
  testing::ExpectIdsExhaustedAt(
      ReadNativeJson,
      "{\"format\":\"skeletonlab\",\"nodes\":[\n"
      "{\"id\":4611686018427387904,\"x\":0,\"y\":0,\"z\":0,\"r\":1,\"articulation\":false}]}",
      2);
  // Up to the limit is fine: the document then refuses its next new node.
  ImportResult at = Json(doc("4611686018427387904", "4611686018427387903"));
  EXPECT_EQ(at.skeleton.next_id(), NodeId{kNodeIdLimit});
  EXPECT_OK(CheckIdRoom(at.skeleton));
}

TEST(ReadNativeJsonTest, RefusesTextThatIsNotUtf8) {
  const std::string tail = "\"nodes\":[]}";
  auto refused = [](const std::string& text, std::int64_t line, std::string_view what) {
    JsonInvalid(text, line, "BAD_UTF8");
    StatusOr<ImportResult> r = ReadNativeJson(text);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.status().message().find(what), std::string::npos) << r.status().message();
    EXPECT_EQ(r.status().message().find("empty"), std::string::npos) << r.status().message();
  };
  refused("{\"format\":\"skeletonlab\",\n\"name\":\"caf\xE9\",\n" + tail, 2,
          "the document name is not valid UTF-8");
  refused("{\"format\":\"skeletonlab\",\"name\":\"\xC0\xAF\"," + tail, 1,
          "the document name");  // overlong
  refused("{\"format\":\"skeletonlab\",\"name\":\"\xED\xA0\x80\"," + tail, 1,
          "the document name");  // a surrogate written out
  const std::string head = "{\"format\":\"skeletonlab\"," + tail.substr(0, tail.size() - 1) +
                           ",\n\"comments\":[\n";
  refused(head + "{\"text\":\"\xFF\"}]}", 3, "the text of a comment is not valid UTF-8");
  refused(head + "{\"author\":\"\xFEx\",\"text\":\"ok\"}]}", 3,
          "the author of a comment is not valid UTF-8");
  // Valid UTF-8 of every length is kept as it is.
  ImportResult r = Json("{\"format\":\"skeletonlab\",\"name\":\"caf\xC3\xA9 \xF0\x9F\x90\x99\"," +
                        tail);
  EXPECT_EQ(r.extras.name, "caf\xC3\xA9 \xF0\x9F\x90\x99");
}

}  // namespace
}  // namespace skeletonlab
