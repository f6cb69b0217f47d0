// The typed calls of skeletonlab::client against a real server process:
// replies, decoded error details, per-user metadata, chunked transfers,
// cancellation, deadlines and the health check.
#include "client/cpp/client.h"

#include <gtest/gtest.h>

#include <thread>

#include "server_process.h"
#include "testing/chain_proto.h"

namespace skeletonlab::client {
namespace {

using testing::ServerProcess;

class ClientTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess();
    ASSERT_TRUE(server_->Start()) << server_->log();
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }

  static std::shared_ptr<Connection> Connect(const std::string& user = "") {
    ConnectionOptions o;
    o.address = server_->address();
    o.user = user;
    auto c = Connection::Open(o);
    EXPECT_TRUE(c.ok());
    return *c;
  }

  static std::string NewChain(Client& c, int n) {
    v1::CreateDocumentRequest req;
    req.set_name("chain");
    *req.mutable_skeleton() = testing::ChainProto(n, 0.1);
    auto d = c.CreateDocument(req);
    EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().ToString());
    return d.ok() ? d->id() : "";
  }

  static ServerProcess* server_;
};

ServerProcess* ClientTest::server_ = nullptr;

v1::ApplyCommandsRequest Move(const std::string& doc, std::uint64_t node, double dx) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  v1::MoveOp* m = req.add_commands()->mutable_move();
  m->add_nodes(node);
  m->mutable_translation()->set_x(dx);
  return req;
}

TEST_F(ClientTest, HealthIsServing) {
  Client c(Connect());
  auto h = c.CheckHealth();
  ASSERT_TRUE(h.ok()) << h.error().ToString();
  EXPECT_EQ(*h, HealthStatus::kServing);
  EXPECT_STREQ(HealthStatusName(*h), "SERVING");
}

TEST_F(ClientTest, UnreachableServerIsUnavailable) {
  ConnectionOptions o;
  o.address = "127.0.0.1:" + std::to_string(testing::FreePort());
  o.timeout = std::chrono::milliseconds(3000);
  Client c(*Connection::Open(o));
  auto h = c.CheckHealth();
  ASSERT_FALSE(h.ok());
  EXPECT_EQ(h.error().code, grpc::StatusCode::UNAVAILABLE);
}

TEST_F(ClientTest, CreateApplyAndReadBack) {
  Client c(Connect());
  std::string doc = NewChain(c, 5);
  auto r = c.ApplyCommands(Move(doc, 4, 2.5));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->revision(), 1u);
  EXPECT_TRUE(r->committed());
  ASSERT_EQ(r->delta().changed_nodes_size(), 1);
  EXPECT_EQ(r->delta().changed_nodes(0).after().position().x(), 6.5);
  v1::GetDocumentRequest get;
  get.set_id(doc);
  get.set_view(v1::FULL);
  auto g = c.GetDocument(get);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->revision(), 1u);
  EXPECT_EQ(g->skeleton().nodes_size(), 5);
}

TEST_F(ClientTest, RefusalsCarryTheirDetails) {
  Client c(Connect());
  std::string doc = NewChain(c, 5);
  auto r = c.ApplyCommands(Move(doc, 99, 1.0));
  ASSERT_FALSE(r.ok());
  const Error& e = r.error();
  EXPECT_EQ(e.code, grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(e.CodeName(), "NOT_FOUND");
  EXPECT_EQ(e.nodes, (std::vector<std::uint64_t>{99}));
  EXPECT_EQ(e.reason, "UNKNOWN_NODE");
  EXPECT_NE(e.ToString().find("node 99"), std::string::npos) << e.ToString();

  // Unlinking the middle of a chain would split it.
  v1::ApplyCommandsRequest unlink;
  unlink.set_document(doc);
  unlink.add_commands()->mutable_unlink()->set_a(1);
  unlink.mutable_commands(0)->mutable_unlink()->set_b(2);
  auto u = c.ApplyCommands(unlink);
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().code, grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(u.error().reason, "WOULD_SPLIT");

  v1::ApplyCommandsRequest stale = Move(doc, 1, 1.0);
  stale.set_expected_revision(7);
  auto s = c.ApplyCommands(stale);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, grpc::StatusCode::ABORTED);
}

TEST_F(ClientTest, UndoConflictNamesWhoChangedTheNode) {
  Client alice(Connect("alice")), bob(Connect("bob"));
  std::string doc = NewChain(alice, 4);
  ASSERT_TRUE(alice.ApplyCommands(Move(doc, 3, 1.0)).ok());
  ASSERT_TRUE(bob.ApplyCommands(Move(doc, 3, 1.0)).ok());
  v1::UndoRequest undo;
  undo.set_document(doc);
  auto r = alice.Undo(undo);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().reason, "UNDO_CONFLICT");
  ASSERT_EQ(r.error().conflicts.size(), 1u);
  EXPECT_EQ(r.error().conflicts[0].node, 3u);
  EXPECT_EQ(r.error().conflicts[0].user, "bob");
  EXPECT_EQ(r.error().conflicts[0].revision, 2u);
  // The user metadata decides who the caller is.
  v1::GetDocumentRequest get;
  get.set_id(doc);
  EXPECT_EQ(alice.GetDocument(get)->document().owner(), "alice");
}

TEST_F(ClientTest, ImportAndExportInSeveralChunks) {
  Client c(Connect());
  // A chain of 40000 nodes in .skel: about 1.3 MB, more than one 1 MiB chunk.
  const int n = 40000;
  std::string text = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n" + std::to_string(n) + "\n";
  for (int i = 0; i < n; ++i) {
    text += std::to_string(i) + " " + std::to_string(i) + " 0.5 0.25 0.125 ";
    if (i == 0)
      text += "1 1\n";
    else if (i == n - 1)
      text += "1 " + std::to_string(i - 1) + "\n";
    else
      text += "2 " + std::to_string(i - 1) + " " + std::to_string(i + 1) + "\n";
  }
  ASSERT_GT(text.size(), 1u << 20);
  v1::ImportHeader h;
  h.set_file_name("long.skel");
  std::uint64_t last_done = 0, total = 0;
  int calls = 0;
  auto r = c.ImportDocument(h, text, [&](std::uint64_t done, std::uint64_t t) {
    last_done = done;
    total = t;
    ++calls;
  });
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->document().nodes(), static_cast<std::uint64_t>(n));
  EXPECT_EQ(r->document().links(), static_cast<std::uint64_t>(n - 1));
  EXPECT_EQ(r->document().name(), "long");
  EXPECT_EQ(r->report().format(), v1::SKEL);
  EXPECT_GE(calls, 2);
  EXPECT_EQ(last_done, text.size());
  EXPECT_EQ(total, text.size());

  v1::ExportDocumentRequest ex;
  ex.set_id(r->document().id());
  ex.set_format(v1::SKEL);
  auto e = c.ExportDocument(ex);
  ASSERT_TRUE(e.ok()) << e.error().ToString();
  EXPECT_EQ(e->report.nodes(), static_cast<std::uint64_t>(n));
  EXPECT_EQ(e->data.size(), e->report.size());
  EXPECT_GT(e->data.size(), 1u << 20);
}

TEST_F(ClientTest, MalformedImportReportsTheLine) {
  Client c(Connect());
  v1::ImportHeader h;
  h.set_file_name("bad.skel");
  auto r = c.ImportDocument(h, "ID Cx Cy Cz RADIUS\n2\n0 0 0 0 0.1 1 1\n1 nan 0 0 0.1 1 0\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(r.error().line, 4);
}

TEST_F(ClientTest, MissingFileFailsBeforeAnyCall) {
  Client c(Connect());
  auto r = c.ImportFile("/nonexistent/skeleton.skel", {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(ClientTest, CancelledTokenCancelsCalls) {
  Client c(Connect());
  CancelToken token;
  token.Cancel();
  CallOptions call;
  call.cancel = &token;
  auto r = c.ListAllDocuments(call);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, grpc::StatusCode::CANCELLED);
}

TEST_F(ClientTest, CancelEndsAnOpenWatch) {
  Client c(Connect());
  std::string doc = NewChain(c, 3);
  CancelToken token;
  CallOptions call;
  call.cancel = &token;
  v1::WatchRequest req;
  req.set_id(doc);
  auto stream = c.Watch(req, call);
  v1::WatchEvent e;
  ASSERT_TRUE(stream->Read(&e));
  EXPECT_TRUE(e.has_snapshot());
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    token.Cancel();
  });
  while (stream->Read(&e)) {
  }
  canceller.join();
  auto end = stream->Finish();
  ASSERT_FALSE(end.ok());
  EXPECT_EQ(end.error().code, grpc::StatusCode::CANCELLED);
}

TEST_F(ClientTest, DeadlineEndsAWatch) {
  Client c(Connect());
  std::string doc = NewChain(c, 3);
  CallOptions call;
  call.timeout = std::chrono::milliseconds(300);
  v1::WatchRequest req;
  req.set_id(doc);
  auto start = std::chrono::steady_clock::now();
  auto stream = c.Watch(req, call);
  v1::WatchEvent e;
  while (stream->Read(&e)) {
  }
  auto end = stream->Finish();
  ASSERT_FALSE(end.ok());
  EXPECT_EQ(end.error().code, grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST_F(ClientTest, HistoryCollaborationAndComments) {
  Client c(Connect("erin"));
  std::string doc = NewChain(c, 4);
  ASSERT_TRUE(c.ApplyCommands(Move(doc, 0, -1.0)).ok());
  v1::ListRevisionsRequest lr;
  lr.set_document(doc);
  auto revs = c.ListRevisions(lr);
  ASSERT_TRUE(revs.ok());
  ASSERT_EQ(revs->revisions_size(), 2);
  EXPECT_EQ(revs->revisions(0).op(), "move");
  EXPECT_EQ(revs->revisions(0).author(), "erin");
  v1::RestoreRevisionRequest rr;
  rr.set_document(doc);
  rr.set_revision(0);
  auto restored = c.RestoreRevision(rr);
  ASSERT_TRUE(restored.ok());
  EXPECT_EQ(restored->revision(), 2u);

  v1::SetSelectionRequest sel;
  sel.set_document(doc);
  sel.add_nodes(1);
  sel.add_nodes(2);
  auto s = c.SetSelection(sel);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->nodes_size(), 2);
  v1::SelectionHistoryRequest hist;
  hist.set_document(doc);
  auto undone = c.UndoSelection(hist);
  ASSERT_TRUE(undone.ok());
  EXPECT_EQ(undone->nodes_size(), 0);
  EXPECT_EQ(c.RedoSelection(hist)->nodes_size(), 2);
  EXPECT_EQ(c.GetSelection(hist)->nodes_size(), 2);
  v1::ListPresenceRequest lp;
  lp.set_document(doc);
  EXPECT_TRUE(c.ListPresence(lp).ok());

  v1::AddCommentRequest add;
  add.set_document(doc);
  add.set_text("here");
  add.set_node(2);
  auto cm = c.AddComment(add);
  ASSERT_TRUE(cm.ok());
  v1::ResolveCommentRequest res;
  res.set_document(doc);
  res.set_comment(cm->id());
  res.set_resolved(true);
  EXPECT_TRUE(c.ResolveComment(res)->resolved());
  v1::EditCommentRequest ed;
  ed.set_document(doc);
  ed.set_comment(cm->id());
  ed.set_text("there");
  EXPECT_EQ(c.EditComment(ed)->text(), "there");
  v1::ListCommentsRequest lc;
  lc.set_document(doc);
  lc.set_include_resolved(true);
  EXPECT_EQ(c.ListComments(lc)->comments_size(), 1);
  v1::DeleteCommentRequest del;
  del.set_document(doc);
  del.set_comment(cm->id());
  EXPECT_TRUE(c.DeleteComment(del).ok());
  EXPECT_EQ(c.ListComments(lc)->comments_size(), 0);

  v1::RenameDocumentRequest ren;
  ren.set_id(doc);
  ren.set_name("renamed");
  EXPECT_EQ(c.RenameDocument(ren)->name(), "renamed");
  v1::DeleteDocumentRequest dd;
  dd.set_id(doc);
  EXPECT_TRUE(c.DeleteDocument(dd).ok());
  v1::GetDocumentRequest get;
  get.set_id(doc);
  EXPECT_EQ(c.GetDocument(get).error().code, grpc::StatusCode::NOT_FOUND);
}

TEST_F(ClientTest, UploadAttachAndDownloadAMesh) {
  Client c(Connect());
  // A closed tetrahedron.
  const std::string off =
      "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  v1::MeshHeader h;
  h.set_file_name("tetra.off");
  auto m = c.UploadMesh(h, off);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->vertices(), 4u);
  EXPECT_EQ(m->faces(), 4u);
  EXPECT_TRUE(m->closed());
  // Content-addressed: the same bytes, the same id.
  EXPECT_EQ(c.UploadMesh(h, off)->id(), m->id());

  std::string doc = NewChain(c, 3);
  v1::AttachMeshRequest attach;
  attach.set_document(doc);
  attach.set_mesh(m->id());
  ASSERT_TRUE(c.AttachMesh(attach).ok());
  v1::GetMeshRequest by_doc;
  by_doc.set_document(doc);
  auto got = c.GetMesh(by_doc);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->id(), m->id());

  v1::GetMeshRequest get;
  get.set_mesh(m->id());
  auto data = c.DownloadMesh(get);
  ASSERT_TRUE(data.ok()) << data.error().ToString();
  EXPECT_EQ(data->mesh.id(), m->id());
  ASSERT_EQ(data->vertices.size(), 12u);
  ASSERT_EQ(data->faces.size(), 12u);
  for (std::uint32_t f : data->faces) EXPECT_LT(f, 4u);
  float sum = 0;
  for (float v : data->vertices) sum += v;
  EXPECT_FLOAT_EQ(sum, 3.0f);

  v1::GetMeshRequest unknown;
  unknown.set_mesh("0123456789abcdef");
  EXPECT_EQ(c.DownloadMesh(unknown).error().code, grpc::StatusCode::NOT_FOUND);
}

TEST(ConnectionTest, TlsNeedsBothCertificateAndKey) {
  ConnectionOptions o;
  o.tls.cert_file = "/nonexistent/cert.pem";
  auto c = Connection::Open(o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, grpc::StatusCode::INVALID_ARGUMENT);
  o.tls.key_file = "/nonexistent/key.pem";
  c = Connection::Open(o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("/nonexistent/cert.pem"), std::string::npos);
}

TEST(ConnectionTest, OptionsFromEnvironment) {
  setenv("SKELETONLAB_SERVER", "unix:/tmp/skeletonlab.sock", 1);
  setenv("SKELETONLAB_TOKEN", "t0k3n", 1);
  ConnectionOptions o = ConnectionOptions::FromEnvironment();
  EXPECT_EQ(o.address, "unix:/tmp/skeletonlab.sock");
  EXPECT_EQ(o.token, "t0k3n");
  unsetenv("SKELETONLAB_SERVER");
  unsetenv("SKELETONLAB_TOKEN");
  o = ConnectionOptions::FromEnvironment();
  EXPECT_EQ(o.address, "127.0.0.1:50051");
  EXPECT_EQ(o.token, "");
}

}  // namespace
}  // namespace skeletonlab::client
