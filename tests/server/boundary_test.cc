// Input at the API boundary that once reached an internal check or broke
// every reply: node ids near 2^64 (an import, CreateDocument, the edit that
// would wrap), and text that is not UTF-8 (in a file, an import header, a
// rename, a comment, a mesh file name, a document id). Each is refused with
// its code and reason, changes nothing, and the listing still works for
// everyone. Also the helpers of convert/text.h.
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <future>
#include <limits>

#include "convert/text.h"
#include "server_test_util.h"

namespace skeletonlab::testing {
namespace {

constexpr std::uint64_t kLargestId = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kLimit = std::uint64_t{1} << 62;  // kNodeIdLimit

// What the details of a refusal say.
std::string ReasonOf(const grpc::Status& st) { return DetailOf(st).reason(); }

class BoundaryTest : public ::testing::Test {
 protected:
  grpc::Status Import(const v1::ImportHeader& header, const std::string& data,
                      v1::ImportDocumentResponse* resp) {
    auto ctx = As("alice");
    auto writer = server_.documents()->ImportDocument(ctx.get(), resp);
    v1::ImportDocumentRequest msg;
    *msg.mutable_header() = header;
    msg.set_chunk(data);
    writer->Write(msg);
    writer->WritesDone();
    return writer->Finish();
  }
  grpc::Status ImportJson(const std::string& data, v1::ImportDocumentResponse* resp = nullptr) {
    v1::ImportDocumentResponse ignored;
    v1::ImportHeader header;
    header.set_file_name("doc.json");
    return Import(header, data, resp ? resp : &ignored);
  }
  // The listing works, and holds `n` documents.
  void ExpectListing(int n) {
    v1::ListDocumentsResponse list;
    grpc::Status st = server_.documents()->ListDocuments(As("alice").get(), {}, &list);
    ASSERT_TRUE(st.ok()) << st.error_code() << " " << st.error_message();
    EXPECT_EQ(list.documents_size(), n);
  }
  std::string CreateChain(int n, const std::string& name = "chain") {
    v1::CreateDocumentRequest req;
    req.set_name(name);
    *req.mutable_skeleton() = ChainProto(n);
    v1::Document doc;
    grpc::Status st = server_.documents()->CreateDocument(As("alice").get(), req, &doc);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return doc.id();
  }
  v1::Document Describe(const std::string& id) {
    v1::GetDocumentRequest get;
    get.set_id(id);
    v1::GetDocumentResponse resp;
    grpc::Status st = server_.documents()->GetDocument(As("alice").get(), get, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return resp.document();
  }
  grpc::Status AddNode(const std::string& doc, std::uint64_t anchor) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc);
    auto* add = req.add_commands()->mutable_add_node();
    add->set_anchor(anchor);
    add->mutable_position()->set_y(1);
    v1::ApplyCommandsResponse resp;
    return server_.edits()->ApplyCommands(As("alice").get(), req, &resp);
  }

  TestServer server_;
};

std::string JsonDocument(const std::string& next_id, const std::string& name = "n") {
  return "{\"format\":\"skeletonlab\",\"version\":1,\"name\":\"" + name +
         "\",\n\"next_id\":" + next_id +
         ",\n\"nodes\":[\n{\"id\":0,\"x\":0,\"y\":0,\"z\":0,\"r\":1},"
         "\n{\"id\":1,\"x\":1,\"y\":0,\"z\":0,\"r\":1}],\n\"links\":[[0,1]]}\n";
}

TEST_F(BoundaryTest, ImportWithTheLargestNextIdIsRefused) {
  // It used to import, and the second node added aborted the server, after
  // every restart too.
  grpc::Status st = ImportJson(JsonDocument(std::to_string(kLargestId)));
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "IDS_EXHAUSTED");
  EXPECT_EQ(DetailOf(st).line(), 2);
  st = ImportJson(JsonDocument(std::to_string(kLimit + 1)));
  EXPECT_EQ(ReasonOf(st), "IDS_EXHAUSTED") << st.error_message();
  ExpectListing(0);
}

TEST_F(BoundaryTest, ADocumentAtTheIdLimitRefusesNewNodesAndLives) {
  v1::ImportDocumentResponse resp;
  grpc::Status st = ImportJson(JsonDocument(std::to_string(kLimit)), &resp);
  ASSERT_TRUE(st.ok()) << st.error_message();
  const std::string id = resp.document().id();
  for (int attempt = 0; attempt < 2; ++attempt) {
    st = AddNode(id, 1);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
    EXPECT_EQ(ReasonOf(st), "IDS_EXHAUSTED");
    server_.Restart();
  }
  EXPECT_EQ(Describe(id).revision(), 0u);
  EXPECT_EQ(Describe(id).nodes(), 2u);
  ExpectListing(1);
}

TEST_F(BoundaryTest, CreateDocumentWithIdsPastTheLimitIsRefused) {
  v1::CreateDocumentRequest req;
  req.set_name("huge ids");
  *req.mutable_skeleton() = ChainProto(3);
  req.mutable_skeleton()->set_next_id(kLargestId);
  v1::Document doc;
  grpc::Status st = server_.documents()->CreateDocument(As("alice").get(), req, &doc);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "IDS_EXHAUSTED");
  *req.mutable_skeleton() = ChainProto(3);
  req.mutable_skeleton()->mutable_nodes(2)->set_id(kLargestId);
  req.mutable_skeleton()->mutable_links(1)->set_b(kLargestId);
  st = server_.documents()->CreateDocument(As("alice").get(), req, &doc);
  EXPECT_EQ(ReasonOf(st), "IDS_EXHAUSTED") << st.error_message();
  ExpectListing(0);
}

TEST_F(BoundaryTest, ImportedNameThatIsNotUtf8IsRefused) {
  // From the file: the reader names the field and the line.
  grpc::Status st = ImportJson(JsonDocument("2", "caf\xE9"));
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  EXPECT_EQ(DetailOf(st).line(), 1);
  EXPECT_NE(st.error_message().find("the document name is not valid UTF-8"), std::string::npos)
      << st.error_message();
  // From the import header: it used to be read as the end of the stream
  // ("the skeleton file is empty").
  for (bool name : {true, false}) {
    v1::ImportHeader header;
    header.set_file_name(name ? "doc.json" : "caf\xE9.json");
    if (name) header.set_name(std::string("\xFF\xFE", 2));
    v1::ImportDocumentResponse resp;
    st = Import(header, JsonDocument("2"), &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
    EXPECT_EQ(ReasonOf(st), "BAD_UTF8") << st.error_message();
    EXPECT_NE(st.error_message().find(name ? "the document name" : "the file name"),
              std::string::npos)
        << st.error_message();
    EXPECT_NE(st.error_message().find(name ? "ImportHeader.name" : "ImportHeader.file_name"),
              std::string::npos)
        << st.error_message();
    EXPECT_EQ(st.error_message().find("empty"), std::string::npos) << st.error_message();
  }
  ExpectListing(0);
  // The same file with a UTF-8 name imports.
  v1::ImportDocumentResponse ok;
  ASSERT_TRUE(ImportJson(JsonDocument("2", "caf\xC3\xA9"), &ok).ok());
  EXPECT_EQ(ok.document().name(), "caf\xC3\xA9");
  ExpectListing(1);
}

TEST_F(BoundaryTest, RenameToTextThatIsNotUtf8IsRefused) {
  const std::string id = CreateChain(3, "before");
  v1::RenameDocumentRequest rename;
  rename.set_id(id);
  rename.set_name("caf\xE9");
  v1::Document doc;
  grpc::Status st = server_.documents()->RenameDocument(As("alice").get(), rename, &doc);
  // It used to be UNIMPLEMENTED with an empty message.
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  EXPECT_NE(st.error_message().find("RenameDocument"), std::string::npos) << st.error_message();
  EXPECT_NE(st.error_message().find("name"), std::string::npos) << st.error_message();
  EXPECT_EQ(Describe(id).name(), "before");
  EXPECT_EQ(Describe(id).revision(), 0u);
  ExpectListing(1);
}

TEST_F(BoundaryTest, CommentThatIsNotUtf8IsRefused) {
  const std::string id = CreateChain(3);
  v1::AddCommentRequest add;
  add.set_document(id);
  add.set_text("ok");
  v1::Comment comment;
  ASSERT_TRUE(server_.collaboration()->AddComment(As("alice").get(), add, &comment).ok());
  add.set_text("centr\xE9?");
  v1::Comment refused;
  grpc::Status st = server_.collaboration()->AddComment(As("alice").get(), add, &refused);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  EXPECT_NE(st.error_message().find("text"), std::string::npos) << st.error_message();
  v1::EditCommentRequest edit;
  edit.set_document(id);
  edit.set_comment(comment.id());
  edit.set_text("\xC0\xAF");  // an overlong '/'
  st = server_.collaboration()->EditComment(As("alice").get(), edit, &refused);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  EXPECT_NE(st.error_message().find("text"), std::string::npos) << st.error_message();
  v1::ListCommentsRequest list;
  list.set_document(id);
  v1::ListCommentsResponse comments;
  ASSERT_TRUE(server_.collaboration()->ListComments(As("alice").get(), list, &comments).ok());
  ASSERT_EQ(comments.comments_size(), 1);
  EXPECT_EQ(comments.comments(0).text(), "ok");
  ExpectListing(1);
}

TEST_F(BoundaryTest, MeshFileNameThatIsNotUtf8IsRefused) {
  auto ctx = As("alice");
  v1::Mesh mesh;
  auto writer = server_.meshes()->UploadMesh(ctx.get(), &mesh);
  v1::UploadMeshRequest msg;
  msg.mutable_header()->set_file_name("t\xE9trahedron.off");
  msg.set_chunk("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  writer->Write(msg);
  writer->WritesDone();
  grpc::Status st = writer->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  EXPECT_NE(st.error_message().find("the mesh file name"), std::string::npos)
      << st.error_message();
}

TEST_F(BoundaryTest, AnyRequestThatDoesNotParseIsInvalidArgument) {
  const std::string id = CreateChain(2);
  v1::GetDocumentRequest get;
  get.set_id(std::string("\xFF\xFE", 2));
  v1::GetDocumentResponse got;
  grpc::Status st = server_.documents()->GetDocument(As("alice").get(), get, &got);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  EXPECT_NE(st.error_message().find("GetDocument"), std::string::npos) << st.error_message();
  // A server-streaming method too.
  v1::ExportDocumentRequest exp;
  exp.set_id(std::string("\xC3", 1));
  auto ctx = As("alice");
  auto reader = server_.documents()->ExportDocument(ctx.get(), exp);
  v1::ExportDocumentResponse chunk;
  while (reader->Read(&chunk)) {
  }
  st = reader->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_EQ(ReasonOf(st), "BAD_UTF8");
  // A good request still answers.
  EXPECT_EQ(Describe(id).nodes(), 2u);
}

TEST_F(BoundaryTest, UnknownMethodsAndBrokenBytes) {
  grpc::GenericStub stub(server_.channel());
  auto call = [&](const std::string& method, const std::string& body) {
    auto ctx = As("alice");
    grpc::Slice slice(body);
    grpc::ByteBuffer request(&slice, 1), response;
    std::promise<grpc::Status> done;
    stub.UnaryCall(ctx.get(), method, grpc::StubOptions(), &request, &response,
                   [&done](grpc::Status s) { done.set_value(std::move(s)); });
    return done.get_future().get();
  };
  // No such method: gRPC's UNIMPLEMENTED, untouched.
  grpc::Status st = call("/skeletonlab.v1.DocumentService/NoSuchMethod", "");
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNIMPLEMENTED) << st.error_message();
  // A length past the end: not a message at all.
  st = call("/skeletonlab.v1.DocumentService/GetDocument", std::string("\x0a\x7f", 2));
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_NE(st.error_message().find("GetDocumentRequest"), std::string::npos)
      << st.error_message();
  st = call("/skeletonlab.v1.DocumentService/ListDocuments", std::string("\x08\xff", 2));
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  // And the server goes on.
  ExpectListing(0);
}

// A store written before these checks may hold a name that is not UTF-8: the
// listing and the document still work, showing it escaped. (Needs the reads
// of stored rows to go through ShownText: DocumentState::DescribeLocked and
// Registry::List.)
TEST(BoundaryStoreTest, AStoredNameThatIsNotUtf8IsShownEscaped) {
  TempDir dir;
  const std::string data = dir.path() + "/data";
  std::string id;
  {
    TestServer server(data);
    v1::CreateDocumentRequest req;
    req.set_name("placeholder");
    *req.mutable_skeleton() = ChainProto(2);
    v1::Document doc;
    ASSERT_TRUE(server.documents()->CreateDocument(As("alice").get(), req, &doc).ok());
    id = doc.id();
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((data + "/skeletonlab.db").c_str(), &db), SQLITE_OK);
  const std::string sql = "UPDATE documents SET name = CAST(X'636166E9' AS TEXT) WHERE id = '" +
                          id + "';";
  char* err = nullptr;
  int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  std::string message = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << message;
  TestServer server(data);
  for (int pass = 0; pass < 2; ++pass) {  // from the stored row, then the loaded document
    v1::ListDocumentsResponse list;
    grpc::Status st = server.documents()->ListDocuments(As("alice").get(), {}, &list);
    ASSERT_TRUE(st.ok()) << st.error_code() << " " << st.error_message();
    ASSERT_EQ(list.documents_size(), 1);
    EXPECT_EQ(list.documents(0).name(), "caf\\xE9");
    v1::GetDocumentRequest get;
    get.set_id(id);
    v1::GetDocumentResponse resp;
    st = server.documents()->GetDocument(As("alice").get(), get, &resp);
    ASSERT_TRUE(st.ok()) << st.error_code() << " " << st.error_message();
    EXPECT_EQ(resp.document().name(), "caf\\xE9");
  }
}

// ---------------------------------------------------------------- convert/text.h

TEST(TextTest, CheckTextNamesTheFieldAndTheByte) {
  EXPECT_TRUE(server::CheckText("caf\xC3\xA9", "the document name").ok());
  Status st = server::CheckText("caf\xE9", "the document name");
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(st.reason(), "BAD_UTF8");
  EXPECT_EQ(st.message(), "the document name is not valid UTF-8 (byte 4 is 0xE9)");
}

TEST(TextTest, EscapeTextFieldsMakesAReplySerializable) {
  v1::Document d;
  d.set_id("d1");
  d.set_name("caf\xE9");
  v1::ListDocumentsResponse list;
  *list.add_documents() = d;
  *list.add_documents() = d;
  list.mutable_documents(0)->set_name("fine \xC3\xA9");
  EXPECT_EQ(server::FindInvalidUtf8Field(list), "documents[1].name");
  server::EscapeTextFields(&list);
  EXPECT_EQ(server::FindInvalidUtf8Field(list), "");
  EXPECT_EQ(list.documents(0).name(), "fine \xC3\xA9");
  EXPECT_EQ(list.documents(1).name(), "caf\\xE9");
  v1::ListDocumentsResponse back;
  EXPECT_TRUE(back.ParseFromString(list.SerializeAsString()));
  EXPECT_EQ(server::ShownText("caf\xE9"), "caf\\xE9");
}

TEST(TextTest, UnreadableMessageNamesTheFieldAParserStoppedAt) {
  v1::ImportDocumentRequest partial;
  partial.mutable_header()->set_file_name("a.json");
  partial.mutable_header()->set_name("\xFF");
  Status st = server::UnreadableMessage(partial, "nothing was imported");
  EXPECT_EQ(st.reason(), "BAD_UTF8");
  EXPECT_EQ(st.message(),
            "the document name is not valid UTF-8 (byte 1 is 0xFF; ImportHeader.name); nothing "
            "was imported");
  partial.mutable_header()->set_name("ok");
  EXPECT_EQ(server::UnreadableMessage(partial, "nothing").reason(), "BAD_REQUEST");
}

TEST(TextTest, ParseStoredOpensMessagesWrittenWithBadText) {
  v1::Comment c;
  c.set_id("c1");
  c.set_author("ann");
  c.set_text("centr\xE9?");  // as an older server stored a comment imported from a file
  c.set_node(7);
  const std::string blob = c.SerializeAsString();  // C++ serializes it, with an error log
  v1::Comment strict;
  ASSERT_FALSE(strict.ParseFromString(blob));
  v1::Comment read;
  ASSERT_TRUE(server::ParseStored(blob, &read));
  EXPECT_EQ(read.id(), "c1");
  EXPECT_EQ(read.author(), "ann");
  EXPECT_EQ(read.text(), "centr\\xE9?");
  EXPECT_EQ(read.node(), 7u);
  v1::Comment plain;
  ASSERT_TRUE(server::ParseStored(read.SerializeAsString(), &plain));
  EXPECT_EQ(plain.text(), read.text());
  EXPECT_FALSE(server::ParseStored(std::string("\x0A\x05", 2), &plain));  // cut short
}

}  // namespace
}  // namespace skeletonlab::testing
