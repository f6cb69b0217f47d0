// Hostile and broken clients against the real server process (with an auth
// file): garbage bytes and truncated HTTP/2 on the port, oversized messages,
// huge and deeply nested batches, NaN and infinite coordinates, unknown ids,
// every malformed file kind, and a client that opens many watches and never
// reads. After each, the server still answers health and a bystander's
// document is unchanged. Also: a client that goes away mid-upload leaves
// nothing behind, and shutdown reports NOT_SERVING.
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <future>
#include <limits>
#include <random>
#include <thread>

#include "convert/convert.h"
#include "security_test_util.h"

namespace skeletonlab::testing {
namespace {

using grpc::StatusCode;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class HostileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    std::string users = dir_->path() + "/users";
    alice_ = new std::string(AddUserToken(users, "alice"));
    bob_ = new std::string(AddUserToken(users, "bob"));
    server_ = new ServerProcess(dir_->path(), {"--auth-file", users});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete alice_;
    delete bob_;
    delete dir_;
  }
  void SetUp() override {
    // The bystander: Bob's document, which no attack may touch.
    v1::CreateDocumentRequest req;
    req.set_name("bystander");
    *req.mutable_skeleton() = ChainProto(8);
    v1::Document d;
    ASSERT_TRUE(Docs()->CreateDocument(WithToken(*bob_).get(), req, &d).ok());
    bystander_ = d.id();
    bystander_state_ = State(bystander_, *bob_);
    // Alice's own target document.
    *req.mutable_skeleton() = ChainProto(6);
    req.set_name("target");
    ASSERT_TRUE(Docs()->CreateDocument(WithToken(*alice_).get(), req, &d).ok());
    target_ = d.id();
  }
  void TearDown() override {
    // The server is alive, healthy on a new connection, and Bob's document is
    // as it was.
    EXPECT_TRUE(server_->running()) << server_->log();
    EXPECT_EQ(Health(server_->NewChannel()), "SERVING");
    EXPECT_EQ(State(bystander_, *bob_), bystander_state_);
  }

  std::unique_ptr<v1::DocumentService::Stub> Docs() {
    return v1::DocumentService::NewStub(server_->channel());
  }
  std::unique_ptr<v1::EditService::Stub> Edits() {
    return v1::EditService::NewStub(server_->channel());
  }
  std::string State(const std::string& doc, const std::string& token) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    req.set_view(v1::FULL);
    v1::GetDocumentResponse resp;
    grpc::Status st = Docs()->GetDocument(WithToken(token).get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return std::to_string(resp.revision()) + "|" + resp.skeleton().SerializeAsString();
  }
  std::uint64_t Revision(const std::string& doc) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    v1::GetDocumentResponse resp;
    EXPECT_TRUE(Docs()->GetDocument(WithToken(*alice_).get(), req, &resp).ok());
    return resp.revision();
  }
  grpc::Status Apply(const v1::Command& c) {
    v1::ApplyCommandsRequest req;
    req.set_document(target_);
    *req.add_commands() = c;
    v1::ApplyCommandsResponse resp;
    return Edits()->ApplyCommands(WithToken(*alice_).get(), req, &resp);
  }
  std::size_t DocumentCount() {
    v1::ListDocumentsRequest req;
    req.set_page_size(1000);
    v1::ListDocumentsResponse resp;
    EXPECT_TRUE(Docs()->ListDocuments(WithToken(*alice_).get(), req, &resp).ok());
    return static_cast<std::size_t>(resp.documents_size());
  }
  grpc::Status Import(const std::string& file_name, const std::string& data,
                      v1::SkeletonFormat format = v1::SKELETON_FORMAT_UNSPECIFIED) {
    v1::ImportDocumentResponse resp;
    auto ctx = WithToken(*alice_);
    auto writer = Docs()->ImportDocument(ctx.get(), &resp);
    v1::ImportDocumentRequest msg;
    msg.mutable_header()->set_file_name(file_name);
    msg.mutable_header()->set_format(format);
    msg.set_chunk(data);
    writer->Write(msg);
    writer->WritesDone();
    return writer->Finish();
  }
  grpc::Status UploadMesh(const std::string& file_name, const std::string& data) {
    v1::Mesh mesh;
    auto ctx = WithToken(*alice_);
    auto writer = v1::MeshService::NewStub(server_->channel())->UploadMesh(ctx.get(), &mesh);
    v1::UploadMeshRequest msg;
    msg.mutable_header()->set_file_name(file_name);
    msg.set_chunk(data);
    writer->Write(msg);
    writer->WritesDone();
    return writer->Finish();
  }
  // A raw HTTP/2 connection past the connection preface and SETTINGS exchange.
  std::unique_ptr<RawConnection> Http2() {
    auto c = std::make_unique<RawConnection>(server_->port());
    EXPECT_TRUE(c->connected());
    c->Send(std::string(h2::kPreface) + h2::Frame(h2::kSettings, 0, 0, ""));
    c->Read(std::chrono::milliseconds(200));  // the server's SETTINGS
    c->Send(h2::Frame(h2::kSettings, h2::kAck, 0, ""));
    return c;
  }

  static TempDir* dir_;
  static std::string* alice_;
  static std::string* bob_;
  static ServerProcess* server_;
  std::string bystander_, bystander_state_, target_;
};

TempDir* HostileTest::dir_ = nullptr;
std::string* HostileTest::alice_ = nullptr;
std::string* HostileTest::bob_ = nullptr;
ServerProcess* HostileTest::server_ = nullptr;

TEST_F(HostileTest, GarbageBytesOnThePort) {
  std::mt19937 rng(7);
  for (std::size_t size : {1u, 24u, 4096u, 1u << 20}) {
    std::string junk(size, '\0');
    for (char& c : junk) c = static_cast<char>(rng());
    SendRaw(server_->port(), junk);
  }
  SendRaw(server_->port(), "GET / HTTP/1.1\r\nHost: localhost\r\n\r\n");
  SendRaw(server_->port(), "\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03" + std::string(500, 'x'));
  SendRaw(server_->port(), std::string(100000, '\0'));
  // Connections opened and closed at once, many times.
  for (int i = 0; i < 200; ++i) RawConnection c(server_->port());
  EXPECT_EQ(Health(server_->NewChannel()), "SERVING");
}

TEST_F(HostileTest, TruncatedAndMalformedHttp2) {
  std::string preface = h2::kPreface;
  // The preface cut short, and the preface alone.
  SendRaw(server_->port(), preface.substr(0, 10));
  SendRaw(server_->port(), preface);
  // A SETTINGS frame cut in the middle.
  SendRaw(server_->port(),
          preface + h2::Frame(h2::kSettings, 0, 0, std::string(12, '\0')).substr(0, 13));
  // A frame announcing 16 MiB, over any frame size limit.
  SendRaw(server_->port(),
          preface + h2::Frame(h2::kSettings, 0, 0, "") + "\xff\xff\xff\x00\x00\x00\x00\x00\x01");
  // HEADERS cut in the middle of the block; HEADERS of garbage HPACK; DATA on stream 0.
  std::string headers = h2::GrpcHeaders("/skeletonlab.v1.DocumentService/ListDocuments", *alice_);
  SendRaw(server_->port(), preface + h2::Frame(h2::kSettings, 0, 0, "") +
                               h2::Frame(h2::kHeaders, h2::kEndHeaders, 1, headers).substr(0, 40));
  SendRaw(server_->port(),
          preface + h2::Frame(h2::kSettings, 0, 0, "") +
              h2::Frame(h2::kHeaders, h2::kEndHeaders, 1, std::string(64, '\xff')));
  SendRaw(server_->port(),
          preface + h2::Frame(h2::kSettings, 0, 0, "") + h2::Frame(h2::kData, 0, 0, "x"));
  // A gRPC message announcing 4 GiB, then a few bytes and the end.
  {
    auto c = Http2();
    c->Send(h2::Frame(h2::kHeaders, h2::kEndHeaders, 1,
                      h2::GrpcHeaders("/skeletonlab.v1.DocumentService/CreateDocument", *alice_)));
    c->Send(h2::Frame(h2::kData, 0, 1, std::string("\x00\xff\xff\xff\xff", 5) + "abc"));
    c->Read(std::chrono::milliseconds(300));
  }
  // A gRPC message cut short with END_STREAM.
  {
    auto c = Http2();
    c->Send(h2::Frame(h2::kHeaders, h2::kEndHeaders, 1,
                      h2::GrpcHeaders("/skeletonlab.v1.DocumentService/CreateDocument", *alice_)));
    std::string msg = h2::GrpcMessage(std::string(100, 'z'));
    c->Send(h2::Frame(h2::kData, h2::kEndStream, 1, msg.substr(0, 50)));
    c->Read(std::chrono::milliseconds(300));
  }
  // A valid request whose body is not protobuf.
  {
    auto c = Http2();
    c->Send(h2::Frame(h2::kHeaders, h2::kEndHeaders, 1,
                      h2::GrpcHeaders("/skeletonlab.v1.EditService/ApplyCommands", *alice_)));
    c->Send(h2::Frame(h2::kData, h2::kEndStream, 1, h2::GrpcMessage(std::string(64, '\xff'))));
    c->Read(std::chrono::milliseconds(300));
  }
  // Many connections left half open, while others are served.
  std::vector<std::unique_ptr<RawConnection>> held;
  for (int i = 0; i < 200; ++i) {
    held.push_back(std::make_unique<RawConnection>(server_->port()));
    held.back()->Send(preface.substr(0, static_cast<std::size_t>(i % preface.size())));
  }
  EXPECT_EQ(Health(server_->NewChannel()), "SERVING");
  v1::ListDocumentsRequest req;
  v1::ListDocumentsResponse resp;
  EXPECT_TRUE(Docs()->ListDocuments(WithToken(*alice_).get(), req, &resp).ok());
}

TEST_F(HostileTest, OversizedMessages) {
  // Over the default 64 MiB request limit.
  v1::CreateDocumentRequest big;
  big.set_name(std::string((64u << 20) + 1, 'n'));
  v1::Document d;
  grpc::Status st = Docs()->CreateDocument(WithToken(*alice_).get(), big, &d);
  EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  // Under the limit but absurd: a name of 1 MiB is refused by the rename rule.
  v1::RenameDocumentRequest rename;
  rename.set_id(target_);
  rename.set_name(std::string(1 << 20, 'n'));
  EXPECT_EQ(Docs()->RenameDocument(WithToken(*alice_).get(), rename, &d).error_code(),
            StatusCode::INVALID_ARGUMENT);
  // A huge page size is clamped, not honoured.
  v1::ListDocumentsRequest list;
  list.set_page_size(4'000'000'000u);
  v1::ListDocumentsResponse listed;
  EXPECT_TRUE(Docs()->ListDocuments(WithToken(*alice_).get(), list, &listed).ok());
}

TEST_F(HostileTest, HugeAndDeeplyNestedBatches) {
  std::string before = State(target_, *alice_);
  v1::ApplyCommandsRequest req;
  req.set_document(target_);
  for (int i = 0; i < 10'001; ++i) {
    auto* m = req.add_commands()->mutable_move();
    m->add_nodes(1);
    m->mutable_translation()->set_x(1e-6);
  }
  v1::ApplyCommandsResponse resp;
  grpc::Status st = Edits()->ApplyCommands(WithToken(*alice_).get(), req, &resp);
  EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_EQ(DetailOf(st).reason(), "BATCH_TOO_LARGE");
  EXPECT_EQ(State(target_, *alice_), before);
  // At the limit it is a legitimate (large) batch: one revision.
  req.mutable_commands()->RemoveLast();
  st = Edits()->ApplyCommands(WithToken(*alice_).get(), req, &resp);
  EXPECT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(resp.revision(), 1u);
  // Raw bytes nesting unknown groups 200 000 deep: the parser's depth limit
  // refuses it without exhausting the stack.
  std::string nested;
  std::string open_group = "\xc3\x3e";  // field 1000, start group
  for (int i = 0; i < 200'000; ++i) nested += open_group;
  std::string doc_field = "\x0a" + std::string(1, static_cast<char>(target_.size())) + target_;
  grpc::GenericStub stub(server_->channel());
  for (const std::string& body :
       {doc_field + nested, nested, doc_field + "\x12\xff\xff\xff\xff\x0f"}) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + *alice_);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    grpc::Slice slice(body);
    grpc::ByteBuffer request(&slice, 1), response;
    std::promise<grpc::Status> done;
    stub.UnaryCall(&ctx, "/skeletonlab.v1.EditService/ApplyCommands", grpc::StubOptions(), &request,
                   &response, [&done](grpc::Status s) { done.set_value(std::move(s)); });
    grpc::Status raw = done.get_future().get();
    EXPECT_FALSE(raw.ok());
    EXPECT_NE(raw.error_code(), StatusCode::UNAVAILABLE) << raw.error_message();
  }
  EXPECT_EQ(Revision(target_), 1u);
}

TEST_F(HostileTest, NaNAndInfiniteCoordinates) {
  std::string before = State(target_, *alice_);
  for (double bad : {kNaN, kInf, -kInf}) {
    // A new document holding one.
    v1::CreateDocumentRequest create;
    *create.mutable_skeleton() = ChainProto(3);
    create.mutable_skeleton()->mutable_nodes(1)->mutable_position()->set_y(bad);
    v1::Document d;
    EXPECT_EQ(Docs()->CreateDocument(WithToken(*alice_).get(), create, &d).error_code(),
              StatusCode::INVALID_ARGUMENT);
    *create.mutable_skeleton() = ChainProto(3);
    create.mutable_skeleton()->mutable_nodes(2)->set_radius(bad);
    EXPECT_EQ(Docs()->CreateDocument(WithToken(*alice_).get(), create, &d).error_code(),
              StatusCode::INVALID_ARGUMENT);
    // Commands carrying one.
    std::vector<v1::Command> commands(7);
    auto* move = commands[0].mutable_move();
    move->add_nodes(1);
    move->mutable_translation()->set_x(bad);
    auto* add = commands[1].mutable_add_node();
    add->set_anchor(5);
    add->mutable_position()->set_z(bad);
    auto* radius = commands[2].mutable_set_radius();
    radius->add_nodes(2);
    radius->set_value(bad);
    auto* scale = commands[3].mutable_set_radius();
    scale->add_nodes(2);
    scale->set_mode(v1::SetRadiusOp::SCALE);
    scale->set_value(bad);
    auto* transform = commands[4].mutable_transform();
    transform->add_nodes(1);
    transform->mutable_rotation()->mutable_axis_angle()->mutable_axis()->set_x(1);
    transform->mutable_rotation()->mutable_axis_angle()->set_angle(bad);
    auto* all = commands[5].mutable_transform_all();
    all->set_scale(bad);
    auto* slide = commands[6].mutable_slide();
    slide->set_node(1);
    slide->set_t(bad);
    for (std::size_t i = 0; i < commands.size(); ++i) {
      grpc::Status st = Apply(commands[i]);
      EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT)
          << "command " << i << " with " << bad << ": " << st.error_message();
    }
  }
  EXPECT_EQ(State(target_, *alice_), before);
  // Files holding one.
  std::size_t docs = DocumentCount();
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"a.swc", "1 0 0 0 0 1 -1\n2 0 nan 0 0 1 1\n"},
           {"a.swc", "1 0 0 0 0 inf -1\n"},
           {"a.obj", "v 0 0 0\nv 1 0 inf\nl 1 2\n"},
           {"a.cg", "# D:3 NV:2 NE:1\nv 0 0 0\nv -inf 0 0\ne 1 2\n"},
           {"a.skel",
            "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 nan 1 1\n"
            "1 1 0 0 0.1 1 0\n"},
       }) {
    grpc::Status st = Import(name, text);
    EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT) << name << ": " << st.error_message();
    EXPECT_GT(DetailOf(st).line(), 0) << name;
  }
  EXPECT_EQ(UploadMesh("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").error_code(),
            StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(DocumentCount(), docs);
}

TEST_F(HostileTest, UnknownIds) {
  std::string before = State(target_, *alice_);
  v1::GetDocumentRequest get;
  v1::GetDocumentResponse got;
  for (const std::string& id :
       {std::string("zzzzzzzz"), std::string(100000, 'a'), std::string("../../etc/passwd"),
        std::string("a'; DROP TABLE documents; --"), std::string("\xc3\xa9t\xc3\xa9")}) {
    get.set_id(id);
    grpc::Status st = Docs()->GetDocument(WithToken(*alice_).get(), get, &got);
    EXPECT_EQ(st.error_code(), StatusCode::NOT_FOUND) << st.error_message();
  }
  // Not UTF-8: the request does not even parse (proto3 strings); refused all the same.
  get.set_id(std::string("\xff\xfe", 2));
  grpc::Status raw = Docs()->GetDocument(WithToken(*alice_).get(), get, &got);
  EXPECT_FALSE(raw.ok());
  EXPECT_NE(raw.error_code(), StatusCode::UNAVAILABLE);
  get.set_id("");
  EXPECT_EQ(Docs()->GetDocument(WithToken(*alice_).get(), get, &got).error_code(),
            StatusCode::INVALID_ARGUMENT);
  get.set_id(target_);
  get.set_revision(1'000'000'000'000u);
  EXPECT_EQ(Docs()->GetDocument(WithToken(*alice_).get(), get, &got).error_code(),
            StatusCode::NOT_FOUND);
  for (std::uint64_t node : {std::uint64_t{999999}, std::numeric_limits<std::uint64_t>::max()}) {
    v1::Command c;
    auto* move = c.mutable_move();
    move->add_nodes(node);
    move->mutable_translation()->set_x(1);
    grpc::Status st = Apply(c);
    EXPECT_EQ(st.error_code(), StatusCode::NOT_FOUND) << st.error_message();
    ASSERT_EQ(DetailOf(st).nodes_size(), 1);
    EXPECT_EQ(DetailOf(st).nodes(0), node);
  }
  // A refusal naming a great many nodes still reaches the client as itself
  // (the details name the first ones and fit the trailers).
  {
    v1::Command c;
    auto* move = c.mutable_move();
    for (std::uint64_t n = 0; n < 20000; ++n) move->add_nodes(1'000'000 + n);
    move->mutable_translation()->set_x(1);
    grpc::Status st = Apply(c);
    EXPECT_EQ(st.error_code(), StatusCode::NOT_FOUND) << st.error_message();
    EXPECT_GE(DetailOf(st).nodes_size(), 1);
    EXPECT_LE(DetailOf(st).nodes_size(), 256);
    EXPECT_LE(st.error_message().size(), 1030u);
  }
  v1::EditCommentRequest edit;
  edit.set_document(target_);
  edit.set_comment("c999");
  edit.set_text("x");
  v1::Comment comment;
  EXPECT_EQ(v1::CollaborationService::NewStub(server_->channel())
                ->EditComment(WithToken(*alice_).get(), edit, &comment)
                .error_code(),
            StatusCode::NOT_FOUND);
  v1::AttachMeshRequest attach;
  attach.set_document(target_);
  attach.set_mesh(std::string(64, 'f'));
  v1::Mesh mesh;
  EXPECT_EQ(v1::MeshService::NewStub(server_->channel())
                ->AttachMesh(WithToken(*alice_).get(), attach, &mesh)
                .error_code(),
            StatusCode::NOT_FOUND);
  // Bob's document through Alice's eyes: as absent as the others.
  get.set_id(bystander_);
  get.set_revision(0);
  EXPECT_EQ(Docs()->GetDocument(WithToken(*alice_).get(), get, &got).error_code(),
            StatusCode::NOT_FOUND);
  EXPECT_EQ(State(target_, *alice_), before);
}

TEST_F(HostileTest, EveryMalformedFileKind) {
  std::size_t docs = DocumentCount();
  struct File {
    std::string name;
    std::string text;
    v1::SkeletonFormat format;
  };
  std::vector<File> skeletons = {
      {"short.skel",
       "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n3\n0 0 0 0 0.1 1 1\n1 1 0 0 0.1 1 0\n",
       v1::SKEL},
      {"bad.skel", "ID\n2\n0 0 0 0 0.1 1 1\n1 1 0 0 -0.1 1 0\n", v1::SKEL},
      {"bad.cg", "# D:3 NV:2 NE:1\nv 0 0 0\nv 1 x 0\ne 1 2\n", v1::CG},
      {"short.cg", "# D:3 NV:3 NE:1\nv 0 0 0\nv 1 0 0\n", v1::CG},
      {"bad.cgr", "# D:3 NV:2 NE:1\nv 0 0 0 -1\nv 1 0 0 0.5\ne 1 2\n", v1::CGR},
      {"bad.cskel", "2 1\n0 0 0\n1 0\n0 1 0 0 0 0\n", v1::CSKEL},
      {"bad.polylines.txt", "3 0 0 0 1 1 1 2 2\n", v1::POLYLINES},
      {"bad.swc", "1 0 0 0 0 1 -1\n2 0 1 0 0 -0.5 1\n", v1::SWC},
      {"bad2.swc", "1 0 0 0 0\n", v1::SWC},
      {"bad.obj", "v 0 0 0\nv 1 0\nl 1 2\n", v1::OBJ},
      {"bad.json", "{\"nodes\": [{\"id\": 0, \"position\": [0, 0", v1::JSON},
      {"bad2.json", "[1, 2, 3]", v1::JSON},
      {"empty.swc", "", v1::SWC},
  };
  for (const File& f : skeletons) {
    for (bool explicit_format : {false, true}) {
      grpc::Status st =
          Import(f.name, f.text, explicit_format ? f.format : v1::SKELETON_FORMAT_UNSPECIFIED);
      EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT)
          << f.name << (explicit_format ? " (format given)" : "") << ": " << st.error_message();
    }
  }
  EXPECT_EQ(Import("mystery.bin", "\x01\x02\x03 not a skeleton").error_code(),
            StatusCode::INVALID_ARGUMENT);
  std::string ply_header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string binary_header = ply_header;
  binary_header.replace(binary_header.find("ascii"), 5, "binary_little_endian");
  std::string stl_binary(80, ' ');
  stl_binary += std::string("\xe8\x03\x00\x00", 4) + std::string(50, '\0');
  std::vector<std::pair<std::string, std::string>> meshes = {
      {"bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
      {"short.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n"},
      {"bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"},
      {"short.ply", ply_header + "0 0 0\n1 0 0\n"},
      {"short-binary.ply", binary_header + std::string(10, '\0')},
      {"bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n"},
      {"short-binary.stl", stl_binary},
      {"empty.off", ""},
      {"garbage.off",
       "\x7f"
       "ELF\x02\x01\x01 not a mesh at all"},
  };
  for (const auto& [name, data] : meshes) {
    grpc::Status st = UploadMesh(name, data);
    EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT) << name << ": " << st.error_message();
  }
  EXPECT_EQ(DocumentCount(), docs);
}

TEST_F(HostileTest, ClientGoneMidUploadLeavesNothing) {
  std::size_t docs = DocumentCount();
  // An SWC cut at a line boundary would import as a smaller skeleton: the
  // server must not take a cancelled stream for a complete file.
  std::string swc;
  for (int i = 1; i <= 2000; ++i)
    swc += std::to_string(i) + " 0 " + std::to_string(i) + " 0 0 1 " +
           (i == 1 ? "-1" : std::to_string(i - 1)) + "\n";
  std::string half = swc.substr(0, swc.find('\n', swc.size() / 2) + 1);
  {
    v1::ImportDocumentResponse resp;
    auto ctx = WithToken(*alice_);
    auto writer = Docs()->ImportDocument(ctx.get(), &resp);
    v1::ImportDocumentRequest msg;
    msg.mutable_header()->set_file_name("cut.swc");
    msg.set_chunk(half);
    ASSERT_TRUE(writer->Write(msg));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ctx->TryCancel();
    EXPECT_EQ(writer->Finish().error_code(), StatusCode::CANCELLED);
  }
  // A header that announced more than arrived: refused as truncated.
  {
    v1::ImportDocumentResponse resp;
    auto ctx = WithToken(*alice_);
    auto writer = Docs()->ImportDocument(ctx.get(), &resp);
    v1::ImportDocumentRequest msg;
    msg.mutable_header()->set_file_name("cut.swc");
    msg.mutable_header()->set_size(swc.size());
    msg.set_chunk(half);
    writer->Write(msg);
    writer->WritesDone();
    grpc::Status st = writer->Finish();
    EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(DetailOf(st).reason(), "TRUNCATED");
  }
  // A raw client that sends half a file and drops the connection.
  {
    auto c = Http2();
    c->Send(h2::Frame(h2::kHeaders, h2::kEndHeaders, 1,
                      h2::GrpcHeaders("/skeletonlab.v1.DocumentService/ImportDocument", *alice_)));
    v1::ImportDocumentRequest msg;
    msg.mutable_header()->set_file_name("cut.swc");
    msg.set_chunk(half.substr(0, 8000));
    c->Send(h2::Frame(h2::kData, 0, 1, h2::GrpcMessage(msg.SerializeAsString())));
    c->Read(std::chrono::milliseconds(100));
    c->Close();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(DocumentCount(), docs);
}

std::size_t ResidentKiB(pid_t pid) {
  std::string status = ReadFileText("/proc/" + std::to_string(pid) + "/status");
  std::size_t at = status.find("VmRSS:");
  return at == std::string::npos ? 0 : std::stoul(status.substr(at + 6));
}

TEST_F(HostileTest, ManyWatchesThatNeverRead) {
  // Alice's document gets some weight, so that snapshots are not tiny.
  v1::CreateDocumentRequest create;
  *create.mutable_skeleton() = ChainProto(2000);
  v1::Document heavy;
  ASSERT_TRUE(Docs()->CreateDocument(WithToken(*alice_).get(), create, &heavy).ok());
  // One raw connection opens 200 watch streams and never reads a byte.
  constexpr int kStreams = 200;
  auto stalled = Http2();
  v1::WatchRequest watch;
  watch.set_id(heavy.id());
  std::string request = h2::GrpcMessage(watch.SerializeAsString());
  std::string burst;
  for (int i = 0; i < kStreams; ++i) {
    std::uint32_t stream = 1 + 2 * static_cast<std::uint32_t>(i);
    burst += h2::Frame(h2::kHeaders, h2::kEndHeaders, stream,
                       h2::GrpcHeaders("/skeletonlab.v1.DocumentService/Watch", *alice_));
    burst += h2::Frame(h2::kData, h2::kEndStream, stream, request);
  }
  ASSERT_TRUE(stalled->Send(burst));
  auto sessions = [&] {
    v1::ListPresenceRequest req;
    req.set_document(heavy.id());
    v1::PresenceUpdate p;
    EXPECT_TRUE(v1::CollaborationService::NewStub(server_->channel())
                    ->ListPresence(WithToken(*alice_).get(), req, &p)
                    .ok());
    std::uint32_t n = 0;
    for (const auto& u : p.presence()) n += u.sessions();
    return n;
  };
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (sessions() < kStreams && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(sessions(), static_cast<std::uint32_t>(kStreams));
  std::size_t rss_before = ResidentKiB(server_->pid());
  // A writer is not slowed: every edit is answered promptly.
  auto edits = Edits();
  double worst_ms = 0;
  for (int i = 0; i < 300; ++i) {
    v1::ApplyCommandsRequest req;
    req.set_document(heavy.id());
    auto* m = req.add_commands()->mutable_move();
    m->add_nodes(static_cast<std::uint64_t>(i % 2000));
    m->mutable_translation()->set_z(0.001);
    v1::ApplyCommandsResponse resp;
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(edits->ApplyCommands(WithToken(*alice_).get(), req, &resp).ok());
    worst_ms = std::max(
        worst_ms,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  EXPECT_LT(worst_ms, 2000.0) << "a stalled watcher slowed a writer";
  std::size_t rss_after = ResidentKiB(server_->pid());
  EXPECT_LT(rss_after, rss_before + 256 * 1024)
      << "stalled watchers made the server grow by " << (rss_after - rss_before) / 1024 << " MiB";
  // Going away frees every one of them.
  stalled->Close();
  until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (sessions() > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(sessions(), 0u);
}

// grpc.health.v1.Health/Watch through the generic API: the statuses it sends
// until the stream ends.
class HealthWatch {
 public:
  explicit HealthWatch(const std::shared_ptr<grpc::Channel>& channel) : stub_(channel) {
    call_ = stub_.PrepareCall(&ctx_, "/grpc.health.v1.Health/Watch", &cq_);
    call_->StartCall(Tag(1));
    Wait(1);
    grpc::Slice empty("");
    grpc::ByteBuffer request(&empty, 1);
    call_->Write(request, Tag(2));
    Wait(2);
    call_->WritesDone(Tag(3));
    Wait(3);
  }
  ~HealthWatch() {
    ctx_.TryCancel();
    grpc::Status st;
    call_->Finish(&st, Tag(9));
    void* tag;
    bool ok;
    while (cq_.Next(&tag, &ok) && tag != Tag(9)) {
    }
    cq_.Shutdown();
    while (cq_.Next(&tag, &ok)) {
    }
  }
  // The next status sent, or "" when the stream ended or nothing came in time.
  std::string Next(std::chrono::seconds timeout) {
    grpc::ByteBuffer response;
    call_->Read(&response, Tag(4));
    void* tag = nullptr;
    bool ok = false;
    auto r = cq_.AsyncNext(&tag, &ok, std::chrono::system_clock::now() + timeout);
    if (r != grpc::CompletionQueue::GOT_EVENT || !ok) return "";
    std::vector<grpc::Slice> slices;
    response.Dump(&slices);
    std::string bytes;
    for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
    if (bytes == std::string("\x08\x01", 2)) return "SERVING";
    if (bytes == std::string("\x08\x02", 2)) return "NOT_SERVING";
    return "UNKNOWN";
  }

 private:
  static void* Tag(std::intptr_t i) { return reinterpret_cast<void*>(i); }
  void Wait(std::intptr_t want) {
    void* tag;
    bool ok;
    while (cq_.Next(&tag, &ok))
      if (tag == Tag(want)) return;
  }
  grpc::GenericStub stub_;
  grpc::ClientContext ctx_;
  grpc::CompletionQueue cq_;
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call_;
};

TEST(RefusalTest, FitsTheTrailersEveryClientAccepts) {
  std::vector<NodeId> nodes;
  for (std::uint64_t n = 0; n < 100000; ++n) nodes.push_back(NodeId{n});
  // A message quoting a long input, with multi-byte characters at the cut.
  std::string message = "no node " + std::string(5000, 'x') + std::string(3000, '\xe9');
  grpc::Status st = server::ToGrpc(
      Status::NotFound(message).WithReason("UNKNOWN_NODE").WithNodes(nodes));
  EXPECT_EQ(st.error_code(), StatusCode::NOT_FOUND);
  EXPECT_LE(st.error_message().size(), 1027u);
  EXPECT_EQ(st.error_message().rfind("...") + 3, st.error_message().size());
  EXPECT_LT(st.error_details().size(), 4096u);
  v1::SkeletonErrorDetail detail = DetailOf(st);
  EXPECT_EQ(detail.reason(), "UNKNOWN_NODE");
  ASSERT_EQ(detail.nodes_size(), 256);
  EXPECT_EQ(detail.nodes(0), 0u);
  EXPECT_EQ(detail.nodes(255), 255u);
  // Short refusals are untouched.
  grpc::Status small = server::ToGrpc(Status::NotFound("no node 7").WithNodes({NodeId{7}}));
  EXPECT_EQ(small.error_message(), "no node 7");
  EXPECT_EQ(DetailOf(small).nodes_size(), 1);
}

TEST(ShutdownTest, HealthSaysNotServingWhileShuttingDown) {
  TempDir dir;
  server::SetLogLevel(server::LogLevel::kWarning);
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.data_dir = dir.path() + "/data";
  auto s = server::SkeletonLabServer::Start(o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  auto channel = MakeChannel((*s)->port());
  auto docs = v1::DocumentService::NewStub(channel);
  v1::CreateDocumentRequest create;
  *create.mutable_skeleton() = ChainProto(3);
  v1::Document d;
  ASSERT_TRUE(docs->CreateDocument(As("alice").get(), create, &d).ok());
  // A change feed that must end when the server goes.
  auto feed_ctx = As("alice");
  v1::WatchRequest watch;
  watch.set_id(d.id());
  auto feed = docs->Watch(feed_ctx.get(), watch);
  v1::WatchEvent e;
  ASSERT_TRUE(feed->Read(&e));
  HealthWatch health(channel);
  ASSERT_EQ(health.Next(std::chrono::seconds(5)), "SERVING");
  auto t0 = std::chrono::steady_clock::now();
  std::thread stopper([&] { (*s)->Shutdown(3); });
  EXPECT_EQ(health.Next(std::chrono::seconds(5)), "NOT_SERVING");
  // The change feed ends, as UNAVAILABLE.
  while (feed->Read(&e)) {
  }
  EXPECT_EQ(feed->Finish().error_code(), StatusCode::UNAVAILABLE);
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  // A shut-down server answers nothing.
  EXPECT_NE(Health(MakeChannel((*s)->port()), std::chrono::seconds(1)), "SERVING");
}

TEST(ShutdownTest, SigtermStopsTheProcessCleanly) {
  TempDir dir;
  ServerProcess server(dir.path());
  ASSERT_TRUE(server.running());
  EXPECT_EQ(server.Stop(SIGTERM), 0);
  EXPECT_NE(server.log().find("msg=stopped"), std::string::npos) << server.log();
}

}  // namespace
}  // namespace skeletonlab::testing

namespace skeletonlab::testing {
namespace {

// SIGTERM while an operation that would run for minutes holds a document: the
// operation stops at its next interruption check, the server stops well
// within its grace period, and nothing of the operation was committed.
TEST(ShutdownTest, SigtermStopsTheServerWhileALongOperationRuns) {
  TempDir dir;
  auto server = std::make_unique<ServerProcess>(dir.path());
  auto docs = v1::DocumentService::NewStub(server->channel());
  v1::CreateDocumentRequest create;
  *create.mutable_skeleton() = ChainProto(50000);
  v1::Document d;
  ASSERT_TRUE(docs->CreateDocument(As("alice").get(), create, &d).ok());
  grpc::Status long_status;
  std::thread runner([&] {
    v1::ApplyCommandsRequest smooth;
    smooth.set_document(d.id());
    smooth.add_commands()->mutable_smooth()->set_iterations(10000);
    v1::ApplyCommandsResponse resp;
    long_status = v1::EditService::NewStub(server->channel())
                      ->ApplyCommands(As("alice").get(), smooth, &resp);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(server->Stop(SIGTERM), 0);
  auto took = std::chrono::steady_clock::now() - start;
  runner.join();
  EXPECT_LT(took, std::chrono::seconds(8)) << "the default grace period is 10 s";
  EXPECT_FALSE(long_status.ok());
  EXPECT_NE(server->log().find("msg=stopped"), std::string::npos);
  // Started again on the same store: the document is as created.
  server = std::make_unique<ServerProcess>(dir.path());
  docs = v1::DocumentService::NewStub(server->channel());
  v1::GetDocumentRequest get;
  get.set_id(d.id());
  v1::GetDocumentResponse r;
  ASSERT_TRUE(docs->GetDocument(As("alice").get(), get, &r).ok());
  EXPECT_EQ(r.revision(), 0u);
}

// While a hostile request is being refused (two million unknown ids in one
// move), the health check and an edit of another document are served.
TEST(HostileIsolationTest, TheServerStaysResponsiveWhileAHugeRequestIsRefused) {
  TempDir dir;
  ServerProcess server(dir.path());
  auto docs = v1::DocumentService::NewStub(server.channel());
  v1::CreateDocumentRequest create;
  *create.mutable_skeleton() = ChainProto(100);
  v1::Document target, other;
  ASSERT_TRUE(docs->CreateDocument(As("alice").get(), create, &target).ok());
  ASSERT_TRUE(docs->CreateDocument(As("bob").get(), create, &other).ok());
  std::atomic<bool> done{false};
  grpc::Status hostile;
  std::thread attacker([&] {
    v1::ApplyCommandsRequest req;
    req.set_document(target.id());
    v1::MoveOp* m = req.add_commands()->mutable_move();
    for (std::uint64_t i = 0; i < 2'000'000; ++i) m->add_nodes(1'000'000 + i);
    m->mutable_translation()->set_x(1);
    v1::ApplyCommandsResponse resp;
    hostile = v1::EditService::NewStub(server.NewChannel())->ApplyCommands(As("alice").get(), req, &resp);
    done = true;
  });
  int served = 0;
  do {
    EXPECT_EQ(Health(server.NewChannel()), "SERVING");
    v1::ApplyCommandsRequest move;
    move.set_document(other.id());
    v1::MoveOp* m = move.add_commands()->mutable_move();
    m->add_nodes(3);
    m->mutable_translation()->set_y(1);
    v1::ApplyCommandsResponse resp;
    auto ctx = As("bob");
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    ASSERT_TRUE(v1::EditService::NewStub(server.channel())->ApplyCommands(ctx.get(), move, &resp).ok());
    ++served;
  } while (!done);
  attacker.join();
  EXPECT_EQ(hostile.error_code(), StatusCode::NOT_FOUND) << hostile.error_message();
  v1::GetDocumentRequest get;
  get.set_id(target.id());
  v1::GetDocumentResponse r;
  ASSERT_TRUE(docs->GetDocument(As("alice").get(), get, &r).ok());
  EXPECT_EQ(r.revision(), 0u) << "the refused request changed nothing";
}

}  // namespace
}  // namespace skeletonlab::testing
