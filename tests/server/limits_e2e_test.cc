// Every limit of the server, end to end with small values so that each is
// reached: message size, nodes per document, commands per batch, mesh faces,
// watchers per document and concurrent long operations per user all refuse
// with RESOURCE_EXHAUSTED and change nothing; resources come back when a
// client goes away; deadlines are honoured with nothing committed.
#include <gtest/gtest.h>

#include <thread>

#include "security_test_util.h"

namespace skeletonlab::testing {
namespace {

using grpc::StatusCode;

constexpr int kMaxNodes = 50;
constexpr int kMaxBatch = 5;
constexpr int kMaxMessage = 65536;
constexpr int kMaxFaces = 200;
constexpr int kMaxWatchers = 3;

class LimitsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    server_ = new ServerProcess(
        dir_->path(), {"--max-nodes", std::to_string(kMaxNodes), "--max-batch",
                       std::to_string(kMaxBatch), "--max-message-bytes",
                       std::to_string(kMaxMessage), "--max-mesh-faces", std::to_string(kMaxFaces),
                       "--max-watchers", std::to_string(kMaxWatchers), "--max-long-calls", "1"});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  std::unique_ptr<v1::DocumentService::Stub> Docs() {
    return v1::DocumentService::NewStub(server_->channel());
  }
  std::unique_ptr<v1::EditService::Stub> Edits() {
    return v1::EditService::NewStub(server_->channel());
  }
  grpc::Status Create(int nodes, v1::Document* d) {
    v1::CreateDocumentRequest req;
    *req.mutable_skeleton() = ChainProto(nodes);
    return Docs()->CreateDocument(As("alice").get(), req, d);
  }
  std::uint64_t Revision(const std::string& doc) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    v1::GetDocumentResponse resp;
    EXPECT_TRUE(Docs()->GetDocument(As("alice").get(), req, &resp).ok());
    return resp.revision();
  }
  std::size_t DocumentCount(const std::string& user) {
    v1::ListDocumentsRequest req;
    req.set_page_size(1000);
    v1::ListDocumentsResponse resp;
    EXPECT_TRUE(Docs()->ListDocuments(As(user).get(), req, &resp).ok());
    return static_cast<std::size_t>(resp.documents_size());
  }
  grpc::Status Import(const std::string& file_name, const std::string& data,
                      std::size_t chunk = 32 * 1024) {
    v1::ImportDocumentResponse resp;
    auto ctx = As("alice");
    auto writer = Docs()->ImportDocument(ctx.get(), &resp);
    for (std::size_t off = 0; off == 0 || off < data.size(); off += chunk) {
      v1::ImportDocumentRequest msg;
      if (off == 0) {
        msg.mutable_header()->set_file_name(file_name);
        msg.mutable_header()->set_size(data.size());
      }
      msg.set_chunk(data.substr(off, chunk));
      if (!writer->Write(msg)) break;
    }
    writer->WritesDone();
    return writer->Finish();
  }
  static void ExpectExhausted(const grpc::Status& st, const std::string& reason) {
    EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
    if (!reason.empty()) {
      EXPECT_EQ(DetailOf(st).reason(), reason) << st.error_message();
    }
  }

  static TempDir* dir_;
  static ServerProcess* server_;
};

TempDir* LimitsTest::dir_ = nullptr;
ServerProcess* LimitsTest::server_ = nullptr;

std::string Swc(int nodes, std::size_t comment_bytes = 0) {
  std::string s = "# " + std::string(comment_bytes, 'c') + "\n";
  for (int i = 1; i <= nodes; ++i)
    s += std::to_string(i) + " 0 " + std::to_string(i) + " 0 0 0.5 " +
         (i == 1 ? "-1" : std::to_string(i - 1)) + "\n";
  return s;
}

TEST_F(LimitsTest, NodesPerDocument) {
  v1::Document d;
  ExpectExhausted(Create(kMaxNodes + 1, &d), "TOO_MANY_NODES");
  std::size_t docs = DocumentCount("alice");
  ExpectExhausted(Import("big.swc", Swc(kMaxNodes + 10)), "TOO_MANY_NODES");
  EXPECT_EQ(DocumentCount("alice"), docs) << "a refused import created a document";
  ASSERT_TRUE(Create(kMaxNodes, &d).ok());
  // Growing a full document: add-node and resample are refused.
  v1::ApplyCommandsRequest add;
  add.set_document(d.id());
  auto* a = add.add_commands()->mutable_add_node();
  a->set_anchor(kMaxNodes - 1);
  a->mutable_position()->set_y(1);
  v1::ApplyCommandsResponse resp;
  ExpectExhausted(Edits()->ApplyCommands(As("alice").get(), add, &resp), "TOO_MANY_NODES");
  v1::ApplyCommandsRequest resample;
  resample.set_document(d.id());
  auto* r = resample.add_commands()->mutable_resample();
  auto* branch = r->add_branches();
  branch->set_a(0);
  branch->set_b(1);
  r->set_count(4 * kMaxNodes);
  ExpectExhausted(Edits()->ApplyCommands(As("alice").get(), resample, &resp), "TOO_MANY_NODES");
  EXPECT_EQ(Revision(d.id()), 0u);
  // Shrinking it is fine.
  v1::ApplyCommandsRequest remove;
  remove.set_document(d.id());
  remove.add_commands()->mutable_remove()->add_nodes(kMaxNodes - 1);
  EXPECT_TRUE(Edits()->ApplyCommands(As("alice").get(), remove, &resp).ok());
}

TEST_F(LimitsTest, CommandsPerBatch) {
  v1::Document d;
  ASSERT_TRUE(Create(10, &d).ok());
  auto batch = [&](int n) {
    v1::ApplyCommandsRequest req;
    req.set_document(d.id());
    for (int i = 0; i < n; ++i) {
      auto* m = req.add_commands()->mutable_move();
      m->add_nodes(i % 10);
      m->mutable_translation()->set_z(0.01);
    }
    return req;
  };
  v1::ApplyCommandsResponse resp;
  ExpectExhausted(Edits()->ApplyCommands(As("alice").get(), batch(kMaxBatch + 1), &resp),
                  "BATCH_TOO_LARGE");
  auto ctx = As("alice");
  auto reader = Edits()->ApplyCommandsWithProgress(ctx.get(), batch(kMaxBatch + 1));
  v1::ApplyCommandsEvent e;
  while (reader->Read(&e)) {
  }
  ExpectExhausted(reader->Finish(), "BATCH_TOO_LARGE");
  EXPECT_EQ(Revision(d.id()), 0u);
  EXPECT_TRUE(Edits()->ApplyCommands(As("alice").get(), batch(kMaxBatch), &resp).ok());
  EXPECT_EQ(Revision(d.id()), 1u);
}

TEST_F(LimitsTest, MessageSize) {
  // A request over the limit is refused by the transport, before any handler.
  v1::CreateDocumentRequest big;
  big.set_name(std::string(kMaxMessage + 1, 'n'));
  v1::Document d;
  grpc::Status st = Docs()->CreateDocument(As("alice").get(), big, &d);
  EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  // A file larger than one message travels in chunks below it.
  std::string file = Swc(10, 4 * kMaxMessage);
  ASSERT_GT(file.size(), 4u * kMaxMessage);
  EXPECT_TRUE(Import("padded.swc", file, kMaxMessage / 2).ok());
  // A chunk over the limit is refused.
  st = Import("padded.swc", file, 2 * kMaxMessage);
  EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  // A header announcing more than the import limit is refused at once.
  v1::ImportDocumentResponse resp;
  auto ctx = As("alice");
  auto writer = Docs()->ImportDocument(ctx.get(), &resp);
  v1::ImportDocumentRequest msg;
  msg.mutable_header()->set_file_name("huge.swc");
  msg.mutable_header()->set_size(std::uint64_t{1} << 40);
  writer->Write(msg);
  writer->WritesDone();
  ExpectExhausted(writer->Finish(), "FILE_TOO_LARGE");
  EXPECT_EQ(Health(server_->channel()), "SERVING");
}

TEST_F(LimitsTest, MeshFaces) {
  auto upload = [&](const std::string& name, const std::string& data) {
    v1::Mesh mesh;
    auto ctx = As("alice");
    auto writer = v1::MeshService::NewStub(server_->channel())->UploadMesh(ctx.get(), &mesh);
    for (std::size_t off = 0; off == 0 || off < data.size(); off += 32768) {
      v1::UploadMeshRequest msg;
      if (off == 0) {
        msg.mutable_header()->set_file_name(name);
        msg.mutable_header()->set_size(data.size());
      }
      msg.set_chunk(data.substr(off, 32768));
      writer->Write(msg);
    }
    writer->WritesDone();
    return writer->Finish();
  };
  std::string tube = TubeOff(9, 12);  // 216 faces
  ExpectExhausted(upload("tube.off", tube), "TOO_MANY_FACES");
  EXPECT_TRUE(upload("small.off", TubeOff(3, 8)).ok());  // 64 faces
}

// Opens watches and keeps them open until the object goes.
struct Watches {
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::WatchEvent>>> readers;
  // The first event of a new watch, or the refusal.
  grpc::Status Open(v1::DocumentService::Stub* stub, const std::string& doc) {
    auto ctx = As("alice");
    v1::WatchRequest req;
    req.set_id(doc);
    auto reader = stub->Watch(ctx.get(), req);
    v1::WatchEvent e;
    if (!reader->Read(&e)) return reader->Finish();
    contexts.push_back(std::move(ctx));
    readers.push_back(std::move(reader));
    return grpc::Status::OK;
  }
  void CloseOne() {
    contexts.back()->TryCancel();
    v1::WatchEvent e;
    while (readers.back()->Read(&e)) {
    }
    readers.back()->Finish();
    readers.pop_back();
    contexts.pop_back();
  }
  ~Watches() {
    while (!readers.empty()) CloseOne();
  }
};

TEST_F(LimitsTest, WatchersPerDocumentComeBackWhenClientsGo) {
  v1::Document d, other;
  ASSERT_TRUE(Create(5, &d).ok());
  ASSERT_TRUE(Create(5, &other).ok());
  auto stub = Docs();
  Watches w;
  for (int i = 0; i < kMaxWatchers; ++i) ASSERT_TRUE(w.Open(stub.get(), d.id()).ok()) << i;
  ExpectExhausted(w.Open(stub.get(), d.id()), "TOO_MANY_WATCHERS");
  // The limit is per document.
  EXPECT_TRUE(w.Open(stub.get(), other.id()).ok());
  w.CloseOne();  // the other document's
  // A watcher that goes away frees its place.
  w.CloseOne();
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  grpc::Status st;
  do {
    st = w.Open(stub.get(), d.id());
    if (st.ok()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (std::chrono::steady_clock::now() < until);
  EXPECT_TRUE(st.ok()) << st.error_message();
  // Many concurrent attempts never get past the limit.
  std::atomic<int> opened{0};
  std::vector<std::thread> threads;
  std::mutex mu;
  std::vector<std::unique_ptr<Watches>> extra;
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&] {
      auto mine = std::make_unique<Watches>();
      if (mine->Open(stub.get(), d.id()).ok()) ++opened;
      std::lock_guard lock(mu);
      extra.push_back(std::move(mine));
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(opened.load(), 0);
}

// Long operations need a mesh large enough for extraction to take a while, so
// they run on their own server with the default face limit.
class LongCallsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<ServerProcess>(dir_.path(),
                                              std::vector<std::string>{"--max-long-calls", "1"});
    std::string off = TubeOff(240, 64);
    v1::Mesh mesh;
    auto ctx = As("alice");
    auto writer = v1::MeshService::NewStub(server_->channel())->UploadMesh(ctx.get(), &mesh);
    for (std::size_t off_at = 0; off_at < off.size(); off_at += 1 << 20) {
      v1::UploadMeshRequest msg;
      if (off_at == 0) msg.mutable_header()->set_file_name("tube.off");
      msg.set_chunk(off.substr(off_at, 1 << 20));
      writer->Write(msg);
    }
    writer->WritesDone();
    ASSERT_TRUE(writer->Finish().ok());
    mesh_ = mesh.id();
  }
  struct Extraction {
    std::unique_ptr<grpc::ClientContext> ctx;
    std::unique_ptr<grpc::ClientReader<v1::ExtractSkeletonEvent>> reader;
  };
  Extraction Start(const std::string& user, std::chrono::milliseconds deadline) {
    Extraction x;
    x.ctx = As(user);
    x.ctx->set_deadline(std::chrono::system_clock::now() + deadline);
    v1::ExtractSkeletonRequest req;
    req.set_mesh(mesh_);
    x.reader = v1::EditService::NewStub(server_->channel())->ExtractSkeleton(x.ctx.get(), req);
    return x;
  }
  static grpc::Status Drain(Extraction& x) {
    v1::ExtractSkeletonEvent e;
    while (x.reader->Read(&e)) {
    }
    return x.reader->Finish();
  }
  std::size_t DocumentCount(const std::string& user) {
    v1::ListDocumentsRequest req;
    v1::ListDocumentsResponse resp;
    EXPECT_TRUE(v1::DocumentService::NewStub(server_->channel())
                    ->ListDocuments(As(user).get(), req, &resp)
                    .ok());
    return static_cast<std::size_t>(resp.documents_size());
  }

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
  std::string mesh_;
};

TEST_F(LongCallsTest, OnePerUserAndTheSlotComesBackOnCancel) {
  Extraction first = Start("alice", std::chrono::seconds(120));
  v1::ExtractSkeletonEvent e;
  ASSERT_TRUE(first.reader->Read(&e)) << "no progress from the first extraction";
  ASSERT_TRUE(e.has_progress()) << "the extraction finished too quickly to test the limit";
  Extraction second = Start("alice", std::chrono::seconds(120));
  grpc::Status st = Drain(second);
  EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_EQ(DetailOf(st).reason(), "TOO_MANY_LONG_CALLS");
  // The limit is per user: Bob may run one meanwhile.
  Extraction bobs = Start("bob", std::chrono::seconds(120));
  // Cancelling frees the slot (once the job has noticed and stopped).
  first.ctx->TryCancel();
  EXPECT_EQ(Drain(first).error_code(), StatusCode::CANCELLED);
  ASSERT_TRUE(bobs.reader->Read(&e)) << bobs.reader->Finish().error_message();
  EXPECT_TRUE(e.has_progress());
  bobs.ctx->TryCancel();
  EXPECT_EQ(Drain(bobs).error_code(), StatusCode::CANCELLED);
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < until) {
    Extraction again = Start("alice", std::chrono::seconds(120));
    if (again.reader->Read(&e) && e.has_progress()) {
      started = true;
      again.ctx->TryCancel();
    }
    Drain(again);
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(started);
  // Nothing of the cancelled extractions was created.
  EXPECT_EQ(DocumentCount("alice"), 0u);
  EXPECT_EQ(DocumentCount("bob"), 0u);
}

TEST_F(LongCallsTest, DeadlinesAreHonouredWithNothingCreated) {
  Extraction x = Start("alice", std::chrono::milliseconds(300));
  EXPECT_EQ(Drain(x).error_code(), StatusCode::DEADLINE_EXCEEDED);
  // The job stops and frees its slot; nothing was created.
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool started = false;
  v1::ExtractSkeletonEvent e;
  while (!started && std::chrono::steady_clock::now() < until) {
    Extraction again = Start("alice", std::chrono::seconds(120));
    if (again.reader->Read(&e) && e.has_progress()) {
      started = true;
      again.ctx->TryCancel();
    }
    Drain(again);
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(started);
  EXPECT_EQ(DocumentCount("alice"), 0u);
}

}  // namespace
}  // namespace skeletonlab::testing
