// Credentials revoked while streams are open, and the start-up rule for
// non-loopback addresses (split from access_e2e_test.cc).
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <thread>

#include "auth.h"
#include "security_test_util.h"

namespace skeletonlab::testing {
namespace {

using grpc::StatusCode;

// Users whose credentials go while their streams are open: removed from the
// auth file, or given a new token. Each test runs its own server, so that the
// users it changes are its own.
class RevocationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auth_ = dir_.path() + "/users";
    for (const char* name : {"olivia", "eddie", "vera"}) tokens_[name] = AddUserToken(auth_, name);
  }
  // A chain document of olivia's, shared with eddie (editor) and vera (viewer).
  std::string SharedChain(v1::DocumentService::Stub* docs, int nodes) {
    v1::CreateDocumentRequest create;
    create.set_name("revocation");
    *create.mutable_skeleton() = ChainProto(nodes);
    v1::Document d;
    grpc::Status st = docs->CreateDocument(WithToken(tokens_["olivia"]).get(), create, &d);
    EXPECT_TRUE(st.ok()) << st.error_message();
    const std::map<std::string, std::string> roles{{"eddie", "editor"}, {"vera", "viewer"}};
    for (const auto& [user, role] : roles) {
      v1::ShareDocumentRequest share;
      share.set_id(d.id());
      share.set_user(user);
      share.set_role(role);
      v1::ShareDocumentResponse resp;
      st = docs->ShareDocument(WithToken(tokens_["olivia"]).get(), share, &resp);
      EXPECT_TRUE(st.ok()) << st.error_message();
    }
    return d.id();
  }
  // Runs `skeletonlab-server ARGS --auth-file AUTH`; true when it succeeded.
  bool UserCommand(const std::string& args) {
    std::string out;
    return RunCommand(std::string(SKELETONLAB_SERVER_BINARY) + " " + args + " --auth-file " +
                          auth_ + " 2>/dev/null",
                      &out) == 0;
  }

  // The auth file's reload interval (the server's default), and what a test
  // allows on top of it for the change to reach the client.
  static constexpr std::chrono::milliseconds kReload{1000};
  static constexpr std::chrono::milliseconds kMargin{2000};

  TempDir dir_;
  std::string auth_;
  std::map<std::string, std::string> tokens_;
};

// Waits until `done` or `limit` passes; returns how long it took.
std::chrono::milliseconds WaitFor(const std::function<bool()>& done,
                                  std::chrono::milliseconds limit) {
  auto start = std::chrono::steady_clock::now();
  while (!done() && std::chrono::steady_clock::now() - start < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                               start);
}

// Through the real server: removing a user ends their change feed, and giving
// a user a new token ends their feed and their long operation (which commits
// nothing), each within the reload interval, with UNAUTHENTICATED
// (CREDENTIALS_REVOKED). The owner's feed on the same document goes on, and
// the presence lists drop the revoked users.
TEST_F(RevocationTest, RevokedUsersStreamsEndAndTheOwnersGoOn) {
  ServerProcess server(dir_.path(), {"--auth-file", auth_});
  auto docs = v1::DocumentService::NewStub(server.channel());
  auto edits = v1::EditService::NewStub(server.channel());
  auto collab = v1::CollaborationService::NewStub(server.channel());
  std::string doc = SharedChain(docs.get(), 2000);
  Feed olivia, eddie, vera;
  olivia.Start(docs.get(), WithToken(tokens_["olivia"]), doc);
  eddie.Start(docs.get(), WithToken(tokens_["eddie"]), doc);
  vera.Start(docs.get(), WithToken(tokens_["vera"]), doc);
  auto presence = [&] {
    v1::ListPresenceRequest req;
    req.set_document(doc);
    v1::PresenceUpdate p;
    EXPECT_TRUE(collab->ListPresence(WithToken(tokens_["olivia"]).get(), req, &p).ok());
    return PresentUsers(p);
  };
  const std::set<std::string> everyone{"eddie", "olivia", "vera"};
  WaitFor([&] { return presence() == everyone; }, std::chrono::seconds(10));
  ASSERT_EQ(presence(), everyone);

  // Eddie's long operation: heavy commands, many of them.
  grpc::ClientContext op_ctx;
  op_ctx.AddMetadata("authorization", "Bearer " + tokens_["eddie"]);
  op_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  v1::ApplyCommandsRequest heavy;
  heavy.set_document(doc);
  for (int i = 0; i < 2000; ++i) {
    auto* r = heavy.add_commands()->mutable_resample();
    r->set_all(true);
    r->set_count(i % 2 == 0 ? 20000 : 2000);
  }
  auto op = edits->ApplyCommandsWithProgress(&op_ctx, heavy);
  v1::ApplyCommandsEvent event;
  ASSERT_TRUE(op->Read(&event));
  ASSERT_TRUE(event.has_progress());
  std::atomic<bool> op_done{false};
  grpc::Status op_status;
  std::thread op_reader([&] {
    v1::ApplyCommandsEvent e;
    while (op->Read(&e)) {
    }
    op_status = op->Finish();
    op_done = true;
  });

  // A new token for eddie: his feed and his operation end.
  ASSERT_TRUE(UserCommand("add-user eddie --replace"));
  auto took = WaitFor([&] { return eddie.done.load() && op_done.load(); }, kReload + kMargin);
  EXPECT_TRUE(eddie.done) << "eddie's feed outlived his token by " << took.count() << " ms";
  EXPECT_TRUE(op_done) << "eddie's operation outlived his token by " << took.count() << " ms";
  if (!op_done) op_ctx.TryCancel();
  op_reader.join();
  if (eddie.done) {
    EXPECT_EQ(eddie.status.error_code(), StatusCode::UNAUTHENTICATED) << eddie.status.error_message();
    EXPECT_EQ(DetailOf(eddie.status).reason(), "CREDENTIALS_REVOKED");
  }
  EXPECT_EQ(op_status.error_code(), StatusCode::UNAUTHENTICATED) << op_status.error_message();
  EXPECT_EQ(DetailOf(op_status).reason(), "CREDENTIALS_REVOKED");

  // Vera removed: her feed ends.
  ASSERT_TRUE(UserCommand("remove-user vera"));
  took = WaitFor([&] { return vera.done.load(); }, kReload + kMargin);
  ASSERT_TRUE(vera.done) << "vera's feed outlived her removal by " << took.count() << " ms";
  EXPECT_EQ(vera.status.error_code(), StatusCode::UNAUTHENTICATED) << vera.status.error_message();
  EXPECT_EQ(DetailOf(vera.status).reason(), "CREDENTIALS_REVOKED");

  // Olivia's feed goes on: it shows her next edit, and nothing of eddie's.
  EXPECT_FALSE(olivia.done);
  WaitFor([&] { return presence() == std::set<std::string>{"olivia"}; }, std::chrono::seconds(5));
  EXPECT_EQ(presence(), std::set<std::string>{"olivia"});
  v1::ApplyCommandsRequest move;
  move.set_document(doc);
  auto* m = move.add_commands()->mutable_move();
  m->add_nodes(1);
  m->mutable_translation()->set_z(0.5);
  v1::ApplyCommandsResponse applied;
  ASSERT_TRUE(edits->ApplyCommands(WithToken(tokens_["olivia"]).get(), move, &applied).ok());
  EXPECT_EQ(applied.revision(), 1u) << "the revoked operation committed something";
  bool saw = false;
  WaitFor(
      [&] {
        std::lock_guard lock(olivia.mu);
        for (const auto& e : olivia.events)
          if (e.has_change() && e.change().revision() == applied.revision()) saw = true;
        return saw;
      },
      std::chrono::seconds(10));
  EXPECT_TRUE(saw);
  EXPECT_FALSE(olivia.done);
  // The old tokens open nothing new.
  Feed again;
  again.Start(docs.get(), WithToken(tokens_["eddie"]), doc);
  ASSERT_TRUE(again.WaitDone(std::chrono::seconds(10)));
  EXPECT_EQ(again.status.error_code(), StatusCode::UNAUTHENTICATED);
}

// In process, with the auth file checked every 50 ms: an export streamed in
// many small chunks stops when the caller's token is renewed, while another
// user's export of the same document goes on.
TEST_F(RevocationTest, ExportStopsWhenTheTokenIsRenewed) {
  server::SetLogLevel(server::LogLevel::kWarning);
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.data_dir = dir_.path() + "/data";
  o.auth_file = auth_;
  o.auth_recheck = std::chrono::milliseconds(50);
  o.limits.chunk_bytes = 4;
  auto s = server::SkeletonLabServer::Start(o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  auto docs = v1::DocumentService::NewStub((*s)->InProcessChannel());
  std::string doc = SharedChain(docs.get(), 20000);
  auto start_export = [&](const std::string& user, grpc::ClientContext* ctx) {
    ctx->AddMetadata("authorization", "Bearer " + tokens_[user]);
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    v1::ExportDocumentRequest req;
    req.set_id(doc);
    req.set_format(v1::JSON);
    return docs->ExportDocument(ctx, req);
  };
  grpc::ClientContext vera_ctx, olivia_ctx;
  auto vera = start_export("vera", &vera_ctx);
  auto olivia = start_export("olivia", &olivia_ctx);
  v1::ExportDocumentResponse chunk;
  ASSERT_TRUE(vera->Read(&chunk));
  ASSERT_TRUE(chunk.has_report());
  const std::uint64_t size = chunk.report().size();
  std::uint64_t vera_bytes = chunk.chunk().size();
  ASSERT_GT(size, 100'000u);  // tens of thousands of chunks: far longer than a reload
  ASSERT_TRUE(UserCommand("add-user vera --replace"));
  while (vera->Read(&chunk)) vera_bytes += chunk.chunk().size();
  grpc::Status st = vera->Finish();
  EXPECT_EQ(st.error_code(), StatusCode::UNAUTHENTICATED) << st.error_message();
  EXPECT_EQ(DetailOf(st).reason(), "CREDENTIALS_REVOKED");
  EXPECT_LT(vera_bytes, size);
  // Olivia's export is not over: it goes on as long as she reads.
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(olivia->Read(&chunk)) << i;
  olivia_ctx.TryCancel();
  while (olivia->Read(&chunk)) {
  }
  EXPECT_EQ(olivia->Finish().error_code(), StatusCode::CANCELLED);
}

TEST(AccessStartTest, NonLoopbackNeedsAnAuthFileOrInsecure) {
  TempDir dir;
  std::string users = dir.path() + "/users";
  ASSERT_TRUE(server::AddUser(users, "alice", false).ok());
  server::SetLogLevel(server::LogLevel::kWarning);
  server::ServerOptions o;
  o.listen = "0.0.0.0:0";
  o.data_dir = dir.path() + "/a";
  auto refused = server::SkeletonLabServer::Start(o);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), skeletonlab::StatusCode::kFailedPrecondition);
  o.auth_file = users;
  auto with_auth = server::SkeletonLabServer::Start(o);
  ASSERT_TRUE(with_auth.ok()) << with_auth.status().ToString();
  EXPECT_TRUE((*with_auth)->authenticates());
  with_auth->reset();
  o.auth_file.clear();
  o.insecure = true;
  o.data_dir = dir.path() + "/b";
  auto insecure = server::SkeletonLabServer::Start(o);
  ASSERT_TRUE(insecure.ok()) << insecure.status().ToString();
  EXPECT_FALSE((*insecure)->authenticates());
  insecure->reset();
  // A broken or missing auth file stops the start.
  o.insecure = false;
  o.listen = "127.0.0.1:0";
  o.auth_file = dir.path() + "/missing";
  EXPECT_EQ(server::SkeletonLabServer::Start(o).status().code(),
            skeletonlab::StatusCode::kNotFound);
  WriteFileText(dir.path() + "/broken", "alice not-a-hash\n");
  o.auth_file = dir.path() + "/broken";
  EXPECT_EQ(server::SkeletonLabServer::Start(o).status().code(),
            skeletonlab::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace skeletonlab::testing
