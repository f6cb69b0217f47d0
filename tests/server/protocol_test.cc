// The API through an in-process channel: every service, the error codes and
// details, undo conflicts between users, idempotent retries, the change feed,
// and recovery after a restart (the listing's counts included, from a store of
// an older schema too).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <map>
#include <optional>
#include <thread>

#include "server_test_util.h"

namespace skeletonlab::testing {
namespace {

class ProtocolTest : public ::testing::Test {
 protected:
  std::string CreateChain(int n, const std::string& user = "alice") {
    v1::CreateDocumentRequest req;
    req.set_name("chain");
    *req.mutable_skeleton() = ChainProto(n);
    v1::Document doc;
    grpc::Status st = server_.documents()->CreateDocument(As(user).get(), req, &doc);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return doc.id();
  }

  grpc::Status Move(const std::string& doc, const std::string& user, std::uint64_t node,
                    double dx, v1::ApplyCommandsResponse* out = nullptr,
                    const std::string& merge_key = {}) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc);
    req.set_merge_key(merge_key);
    auto* m = req.add_commands()->mutable_move();
    m->add_nodes(node);
    m->mutable_translation()->set_x(dx);
    v1::ApplyCommandsResponse resp;
    grpc::Status st = server_.edits()->ApplyCommands(As(user).get(), req, &resp);
    if (out) *out = resp;
    return st;
  }

  // The document at `revision`, or the current one.
  v1::Skeleton Fetch(const std::string& doc, std::optional<std::uint64_t> revision = {}) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    req.set_view(v1::FULL);
    if (revision) req.set_revision(*revision);
    v1::GetDocumentResponse resp;
    grpc::Status st = server_.documents()->GetDocument(As("alice").get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return resp.skeleton();
  }

  double XOf(const v1::Skeleton& s, std::uint64_t id) {
    for (const auto& n : s.nodes())
      if (n.id() == id) return n.position().x();
    ADD_FAILURE() << "no node " << id;
    return 0;
  }

  TestServer server_;
};

TEST_F(ProtocolTest, CreateGetAndList) {
  std::string id = CreateChain(5);
  v1::GetDocumentRequest get;
  get.set_id(id);
  v1::GetDocumentResponse resp;
  ASSERT_TRUE(server_.documents()->GetDocument(As("alice").get(), get, &resp).ok());
  EXPECT_EQ(resp.document().nodes(), 5u);
  EXPECT_EQ(resp.document().links(), 4u);
  EXPECT_EQ(resp.document().components(), 1u);
  EXPECT_EQ(resp.document().branches(), 1u);
  EXPECT_EQ(resp.document().kinds().leaf(), 2u);
  EXPECT_EQ(resp.revision(), 0u);
  EXPECT_EQ(resp.skeleton().nodes_size(), 0);  // BASIC view
  v1::ListDocumentsResponse list;
  ASSERT_TRUE(server_.documents()->ListDocuments(As("alice").get(), {}, &list).ok());
  ASSERT_EQ(list.documents_size(), 1);
  EXPECT_EQ(list.documents(0).id(), id);
  EXPECT_EQ(list.documents(0).nodes(), 5u);
}

TEST_F(ProtocolTest, UnknownDocumentIsNotFound) {
  v1::GetDocumentRequest get;
  get.set_id("nosuchdoc");
  v1::GetDocumentResponse resp;
  grpc::Status st = server_.documents()->GetDocument(As("alice").get(), get, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(ProtocolTest, ApplyUndoRedo) {
  std::string id = CreateChain(4);
  v1::ApplyCommandsResponse r;
  ASSERT_TRUE(Move(id, "alice", 2, 1.5, &r).ok());
  EXPECT_EQ(r.revision(), 1u);
  EXPECT_TRUE(r.committed());
  ASSERT_EQ(r.delta().changed_nodes_size(), 1);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 2), 3.5);
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());
  EXPECT_EQ(ur.revision(), 2u);
  EXPECT_EQ(ur.op(), "move");
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 2), 2.0);
  ASSERT_TRUE(server_.edits()->Redo(As("alice").get(), undo, &ur).ok());
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 2), 3.5);
  // Nothing left to redo.
  grpc::Status st = server_.edits()->Redo(As("alice").get(), undo, &ur);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(DetailOf(st).reason(), "NOTHING_TO_REDO");
}

TEST_F(ProtocolTest, AnEmptyResultCommitsNothing) {
  std::string id = CreateChain(4);
  ASSERT_TRUE(Move(id, "alice", 2, 1.5).ok());  // revision 1
  // remove-spurious with scale 0 finds nothing; a copy changes no document.
  v1::ApplyCommandsRequest req;
  req.set_document(id);
  req.add_commands()->mutable_remove_spurious()->set_scale(0);
  v1::ApplyCommandsResponse r;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), req, &r).ok());
  EXPECT_FALSE(r.committed());
  EXPECT_EQ(r.revision(), 1u);
  ASSERT_EQ(r.reports_size(), 1);
  EXPECT_EQ(r.reports(0).op(), "remove-spurious");
  v1::ApplyCommandsRequest copy;
  copy.set_document(id);
  copy.add_commands()->mutable_copy()->add_nodes(0);
  copy.mutable_commands(0)->mutable_copy()->add_nodes(1);
  copy.mutable_commands(0)->mutable_copy()->set_source(0);
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), copy, &r).ok());
  EXPECT_FALSE(r.committed());
  EXPECT_EQ(r.revision(), 1u);
  // No revision was written and undo undoes the move, the last real change.
  v1::GetDocumentRequest get;
  get.set_id(id);
  v1::GetDocumentResponse doc;
  ASSERT_TRUE(server_.documents()->GetDocument(As("alice").get(), get, &doc).ok());
  EXPECT_EQ(doc.document().revision(), 1u);
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());
  EXPECT_EQ(ur.op(), "move");
  EXPECT_EQ(ur.revision(), 2u);
  // The copy still filled the clipboard.
  v1::ApplyCommandsRequest paste;
  paste.set_document(id);
  paste.add_commands()->mutable_paste()->set_destination(3);
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), paste, &r).ok());
  EXPECT_TRUE(r.committed());
  EXPECT_EQ(r.delta().added_nodes_size(), 1);
}

TEST_F(ProtocolTest, UndoConflictNamesNodeUserAndRevision) {
  std::string id = CreateChain(4);
  ASSERT_TRUE(Move(id, "alice", 1, 1).ok());  // revision 1
  ASSERT_TRUE(Move(id, "bob", 1, 1).ok());    // revision 2
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  grpc::Status st = server_.edits()->Undo(As("alice").get(), undo, &ur);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  v1::SkeletonErrorDetail d = DetailOf(st);
  EXPECT_EQ(d.reason(), "UNDO_CONFLICT");
  ASSERT_EQ(d.nodes_size(), 1);
  EXPECT_EQ(d.nodes(0), 1u);
  ASSERT_GE(d.conflicts_size(), 1);
  EXPECT_EQ(d.conflicts(0).user(), "bob");
  EXPECT_EQ(d.conflicts(0).revision(), 2u);
  EXPECT_NE(st.error_message().find("bob"), std::string::npos);
  // Bob's undo works, then Alice's.
  ASSERT_TRUE(server_.edits()->Undo(As("bob").get(), undo, &ur).ok());
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 1), 1.0);
}

TEST_F(ProtocolTest, RefusalsCarryTheirCodeAndNodes) {
  std::string id = CreateChain(4);
  // Unlinking a chain splits it.
  v1::ApplyCommandsRequest req;
  req.set_document(id);
  auto* u = req.add_commands()->mutable_unlink();
  u->set_a(1);
  u->set_b(2);
  v1::ApplyCommandsResponse resp;
  grpc::Status st = server_.edits()->ApplyCommands(As("alice").get(), req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(DetailOf(st).reason(), "WOULD_SPLIT");
  // Unknown node.
  st = Move(id, "alice", 99, 1);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  ASSERT_EQ(DetailOf(st).nodes_size(), 1);
  EXPECT_EQ(DetailOf(st).nodes(0), 99u);
  // A command without an operation.
  v1::ApplyCommandsRequest empty;
  empty.set_document(id);
  empty.add_commands();
  st = server_.edits()->ApplyCommands(As("alice").get(), empty, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  // Nothing changed.
  v1::GetDocumentRequest get;
  get.set_id(id);
  v1::GetDocumentResponse g;
  ASSERT_TRUE(server_.documents()->GetDocument(As("alice").get(), get, &g).ok());
  EXPECT_EQ(g.revision(), 0u);
}

TEST_F(ProtocolTest, BatchIsAtomicAndOneUndoStep) {
  std::string id = CreateChain(4);
  v1::ApplyCommandsRequest req;
  req.set_document(id);
  auto* m = req.add_commands()->mutable_move();
  m->add_nodes(0);
  m->mutable_translation()->set_y(1);
  auto* mid = req.add_commands()->mutable_midpoint();
  mid->set_a(2);
  mid->set_b(3);
  v1::ApplyCommandsResponse resp;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), req, &resp).ok());
  EXPECT_EQ(resp.revision(), 1u);
  EXPECT_EQ(resp.reports_size(), 2);
  EXPECT_EQ(Fetch(id).nodes_size(), 5);
  // A failing last command leaves nothing.
  v1::ApplyCommandsRequest failing;
  failing.set_document(id);
  *failing.add_commands() = req.commands(0);
  *failing.add_commands() = req.commands(0);
  auto* bad = failing.add_commands()->mutable_move();
  bad->add_nodes(77);
  grpc::Status st = server_.edits()->ApplyCommands(As("alice").get(), failing, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("command 3 of 3: "), std::string::npos);
  EXPECT_EQ(Fetch(id).nodes_size(), 5);
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());
  EXPECT_EQ(Fetch(id).nodes_size(), 4);
}

TEST_F(ProtocolTest, ExpectedRevisionRequestIdAndValidateOnly) {
  std::string id = CreateChain(3);
  v1::ApplyCommandsRequest req;
  req.set_document(id);
  req.set_expected_revision(5);
  auto* m = req.add_commands()->mutable_move();
  m->add_nodes(0);
  m->mutable_translation()->set_x(1);
  v1::ApplyCommandsResponse resp;
  EXPECT_EQ(server_.edits()->ApplyCommands(As("alice").get(), req, &resp).error_code(),
            grpc::StatusCode::ABORTED);
  req.set_expected_revision(0);
  req.set_request_id("r-1");
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), req, &resp).ok());
  EXPECT_EQ(resp.revision(), 1u);
  // The retry returns the first result and applies nothing.
  v1::ApplyCommandsResponse again;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), req, &again).ok());
  EXPECT_EQ(again.revision(), 1u);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), 1.0);
  // validate_only returns the delta and commits nothing.
  v1::ApplyCommandsRequest dry;
  dry.set_document(id);
  dry.set_validate_only(true);
  *dry.add_commands() = req.commands(0);
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), dry, &resp).ok());
  EXPECT_FALSE(resp.committed());
  EXPECT_EQ(resp.delta().changed_nodes_size(), 1);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), 1.0);
}

// After a restart the server remembers no request in memory: a retry is
// answered from the store with the first result and commits nothing.
TEST_F(ProtocolTest, RequestIdRetryAfterRestartReturnsTheFirstResult) {
  std::string id = CreateChain(3);
  v1::ApplyCommandsRequest req;
  req.set_document(id);
  req.set_request_id("r-restart");
  auto* m = req.add_commands()->mutable_move();
  m->add_nodes(0);
  m->mutable_translation()->set_x(1);
  v1::ApplyCommandsResponse first;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), req, &first).ok());
  ASSERT_TRUE(first.committed());
  EXPECT_EQ(first.revision(), 1u);
  ASSERT_TRUE(Move(id, "bob", 2, 1).ok());  // revision 2: the request is not the latest

  server_.Restart();
  v1::ApplyCommandsResponse again;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), req, &again).ok());
  EXPECT_EQ(again.SerializeAsString(), first.SerializeAsString());
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), 1.0);  // moved once
  v1::ListRevisionsRequest lr;
  lr.set_document(id);
  v1::ListRevisionsResponse revs;
  ASSERT_TRUE(server_.history()->ListRevisions(As("alice").get(), lr, &revs).ok());
  EXPECT_EQ(revs.revisions(0).revision(), 2u);  // no second commit

  // The id is the caller's: the same id from another user is a new request.
  v1::ApplyCommandsResponse bobs;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("bob").get(), req, &bobs).ok());
  EXPECT_EQ(bobs.revision(), 3u);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), 2.0);
}

TEST_F(ProtocolTest, MergeKeyMakesOneUndoStep) {
  std::string id = CreateChain(3);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(Move(id, "alice", 0, 0.1, nullptr, "drag-1").ok());
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());
  EXPECT_NEAR(XOf(Fetch(id), 0), 0.0, 1e-12);
  EXPECT_EQ(server_.edits()->Undo(As("alice").get(), undo, &ur).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

TEST_F(ProtocolTest, HistoryTimeTravelAndRestore) {
  std::string id = CreateChain(3);
  ASSERT_TRUE(Move(id, "alice", 0, 1).ok());
  ASSERT_TRUE(Move(id, "bob", 0, 1).ok());
  v1::ListRevisionsRequest lr;
  lr.set_document(id);
  v1::ListRevisionsResponse revs;
  ASSERT_TRUE(server_.history()->ListRevisions(As("alice").get(), lr, &revs).ok());
  ASSERT_EQ(revs.revisions_size(), 3);
  EXPECT_EQ(revs.revisions(0).revision(), 2u);
  EXPECT_EQ(revs.revisions(0).author(), "bob");
  EXPECT_EQ(revs.revisions(0).op(), "move");
  EXPECT_EQ(revs.revisions(2).kind(), "create");
  EXPECT_DOUBLE_EQ(XOf(Fetch(id, 1), 0), 1.0);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id, 0), 0), 0.0);  // the creation revision
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), 2.0);     // absent: the current one
  v1::RestoreRevisionRequest rr;
  rr.set_document(id);
  rr.set_revision(0);
  v1::RestoreRevisionResponse rresp;
  ASSERT_TRUE(server_.history()->RestoreRevision(As("carol").get(), rr, &rresp).ok());
  EXPECT_EQ(rresp.revision(), 3u);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), 0.0);
}

TEST_F(ProtocolTest, WatchDeliversSnapshotThenChangesInOrder) {
  std::string id = CreateChain(3);
  grpc::ClientContext ctx;
  ctx.AddMetadata("x-skeletonlab-user", "watcher");
  v1::WatchRequest wr;
  wr.set_id(id);
  auto reader = server_.documents()->Watch(&ctx, wr);
  v1::WatchEvent e;
  ASSERT_TRUE(reader->Read(&e));
  ASSERT_TRUE(e.has_snapshot());
  EXPECT_EQ(e.snapshot().skeleton().nodes_size(), 3);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(Move(id, "alice", 1, 0.5).ok());
  std::uint64_t expect = 1;
  while (expect <= 5 && reader->Read(&e)) {
    if (!e.has_change()) continue;  // presence, heartbeats
    EXPECT_EQ(e.change().revision(), expect);
    EXPECT_EQ(e.change().author(), "alice");
    ++expect;
  }
  EXPECT_EQ(expect, 6u);
  ctx.TryCancel();
  reader->Finish();
}

TEST_F(ProtocolTest, SelectionAndComments) {
  std::string id = CreateChain(5);
  v1::SetSelectionRequest sel;
  sel.set_document(id);
  sel.add_nodes(1);
  sel.add_nodes(2);
  v1::Selection s;
  ASSERT_TRUE(server_.collaboration()->SetSelection(As("alice").get(), sel, &s).ok());
  EXPECT_EQ(s.nodes_size(), 2);
  sel.clear_nodes();
  sel.set_kind(v1::NODE_KIND_LEAF);
  sel.set_mode(v1::SetSelectionRequest::ADD);
  ASSERT_TRUE(server_.collaboration()->SetSelection(As("alice").get(), sel, &s).ok());
  EXPECT_EQ(s.nodes_size(), 4);
  v1::SelectionHistoryRequest h;
  h.set_document(id);
  ASSERT_TRUE(server_.collaboration()->UndoSelection(As("alice").get(), h, &s).ok());
  EXPECT_EQ(s.nodes_size(), 2);
  v1::SetSelectionRequest unknown;
  unknown.set_document(id);
  unknown.add_nodes(42);
  EXPECT_EQ(server_.collaboration()->SetSelection(As("alice").get(), unknown, &s).error_code(),
            grpc::StatusCode::NOT_FOUND);

  v1::AddCommentRequest add;
  add.set_document(id);
  add.set_node(2);
  add.set_text("is this node centred?");
  v1::Comment c;
  ASSERT_TRUE(server_.collaboration()->AddComment(As("bob").get(), add, &c).ok());
  EXPECT_EQ(c.author(), "bob");
  v1::EditCommentRequest edit;
  edit.set_document(id);
  edit.set_comment(c.id());
  edit.set_text("changed");
  EXPECT_EQ(server_.collaboration()->EditComment(As("alice").get(), edit, &c).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  // An edited text keeps the rules of a new one.
  edit.set_text(std::string(10001, 'x'));
  v1::Comment unchanged;
  grpc::Status too_long = server_.collaboration()->EditComment(As("bob").get(), edit, &unchanged);
  EXPECT_EQ(too_long.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(DetailOf(too_long).reason(), "TOO_LONG");
  v1::ResolveCommentRequest res;
  res.set_document(id);
  res.set_comment(c.id());
  res.set_resolved(true);
  ASSERT_TRUE(server_.collaboration()->ResolveComment(As("alice").get(), res, &c).ok());
  EXPECT_TRUE(c.resolved());
  v1::ListCommentsRequest lc;
  lc.set_document(id);
  v1::ListCommentsResponse comments;
  ASSERT_TRUE(server_.collaboration()->ListComments(As("alice").get(), lc, &comments).ok());
  EXPECT_EQ(comments.comments_size(), 0);
  lc.set_include_resolved(true);
  ASSERT_TRUE(server_.collaboration()->ListComments(As("alice").get(), lc, &comments).ok());
  EXPECT_EQ(comments.comments_size(), 1);
}

TEST_F(ProtocolTest, ImportAndExportSkel) {
  grpc::ClientContext ctx;
  v1::ImportDocumentResponse resp;
  auto writer = server_.documents()->ImportDocument(&ctx, &resp);
  v1::ImportDocumentRequest first;
  first.mutable_header()->set_file_name("tri.skel");
  first.set_chunk("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n3\n");
  ASSERT_TRUE(writer->Write(first));
  v1::ImportDocumentRequest rest;
  rest.set_chunk("0 0 0 0 0.5 1 1\n1 1 0 0 0.5 2 0 2\n2 2 0 0 0.5 1 1\n");
  ASSERT_TRUE(writer->Write(rest));
  writer->WritesDone();
  grpc::Status st = writer->Finish();
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(resp.document().nodes(), 3u);
  EXPECT_EQ(resp.report().format(), v1::SKEL);
  EXPECT_EQ(resp.document().name(), "tri");

  grpc::ClientContext ectx;
  v1::ExportDocumentRequest er;
  er.set_id(resp.document().id());
  er.set_format(v1::JSON);
  auto reader = server_.documents()->ExportDocument(&ectx, er);
  v1::ExportDocumentResponse chunk;
  std::string content;
  bool first_chunk = true;
  while (reader->Read(&chunk)) {
    if (first_chunk) {
      EXPECT_EQ(chunk.report().nodes(), 3u);
      first_chunk = false;
    }
    content += chunk.chunk();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_NE(content.find("skeletonlab"), std::string::npos);

  // A malformed file is refused with the line and creates nothing.
  grpc::ClientContext bctx;
  v1::ImportDocumentResponse bad;
  auto bw = server_.documents()->ImportDocument(&bctx, &bad);
  v1::ImportDocumentRequest broken;
  broken.mutable_header()->set_file_name("bad.skel");
  broken.set_chunk("ID\n2\n0 0 0 0 0.5 1 1\n1 nan 0 0 0.5 1 0\n");
  bw->Write(broken);
  bw->WritesDone();
  st = bw->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(DetailOf(st).line(), 4);
  v1::ListDocumentsResponse list;
  ASSERT_TRUE(server_.documents()->ListDocuments(As("local").get(), {}, &list).ok());
  EXPECT_EQ(list.documents_size(), 1);
}

TEST_F(ProtocolTest, RestartRestoresDocumentsHistoryAndUndoStacks) {
  std::string id = CreateChain(4);
  ASSERT_TRUE(Move(id, "alice", 1, 1).ok());
  ASSERT_TRUE(Move(id, "bob", 2, 1).ok());
  ASSERT_TRUE(Move(id, "alice", 3, 1, nullptr, "k").ok());
  ASSERT_TRUE(Move(id, "alice", 3, 1, nullptr, "k").ok());  // merged
  server_.Restart();
  v1::Skeleton s = Fetch(id);
  EXPECT_DOUBLE_EQ(XOf(s, 3), 5.0);
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());  // the merged drag
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 3), 3.0);
  ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok());  // node 1
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 1), 1.0);
  ASSERT_TRUE(server_.edits()->Undo(As("bob").get(), undo, &ur).ok());
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 2), 2.0);
  server_.Restart();
  ASSERT_TRUE(server_.edits()->Redo(As("bob").get(), undo, &ur).ok());
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 2), 3.0);
  v1::ListRevisionsRequest lr;
  lr.set_document(id);
  v1::ListRevisionsResponse revs;
  ASSERT_TRUE(server_.history()->ListRevisions(As("alice").get(), lr, &revs).ok());
  EXPECT_EQ(revs.revisions(0).revision(), 8u);
}

// A full undo stack (1 000 steps) drops its oldest step on every edit; the
// store deletes those rows in bulk. Across restarts, with dropped rows still
// stored or not, exactly the newest 1 000 steps come back.
TEST_F(ProtocolTest, FullUndoStackSurvivesRestarts) {
  std::string id = CreateChain(3);
  double x0 = XOf(Fetch(id), 0);
  for (int i = 0; i < 1030; ++i) ASSERT_TRUE(Move(id, "alice", 0, 1).ok()) << i;
  server_.Restart();  // 30 dropped steps still stored
  for (int i = 0; i < 70; ++i) ASSERT_TRUE(Move(id, "alice", 0, 1).ok()) << i;
  server_.Restart();
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), x0 + 1100);
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  for (int i = 0; i < 1000; ++i)
    ASSERT_TRUE(server_.edits()->Undo(As("alice").get(), undo, &ur).ok()) << i;
  EXPECT_EQ(server_.edits()->Undo(As("alice").get(), undo, &ur).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), x0 + 100);
  // Redo comes back whole after another restart.
  server_.Restart();
  for (int i = 0; i < 1000; ++i)
    ASSERT_TRUE(server_.edits()->Redo(As("alice").get(), undo, &ur).ok()) << i;
  EXPECT_DOUBLE_EQ(XOf(Fetch(id), 0), x0 + 1100);
}

// What a listing shows of a document's counts.
std::string ListedCounts(const v1::Document& d) {
  const v1::KindCounts& k = d.kinds();
  return "nodes " + std::to_string(d.nodes()) + " links " + std::to_string(d.links()) +
         " components " + std::to_string(d.components()) + " loops " + std::to_string(d.loops()) +
         " branches " + std::to_string(d.branches()) + " kinds " + std::to_string(k.leaf()) + "/" +
         std::to_string(k.joint()) + "/" + std::to_string(k.branching()) + "/" +
         std::to_string(k.articulation()) + "/" + std::to_string(k.isolated());
}

// Documents of every shape, some edited after their creation, keyed by id:
// what GetDocument (which counts the live skeleton) says of them.
std::map<std::string, std::string> MakeShapes(TestServer& server) {
  auto docs = server.documents();
  auto edits = server.edits();
  std::map<std::string, std::string> out;
  auto create = [&](const v1::Skeleton& s) {
    v1::CreateDocumentRequest req;
    *req.mutable_skeleton() = s;
    v1::Document d;
    EXPECT_TRUE(docs->CreateDocument(As("alice").get(), req, &d).ok());
    return d.id();
  };
  auto apply = [&](const std::string& id, const v1::Command& c) {
    v1::ApplyCommandsRequest req;
    req.set_document(id);
    *req.add_commands() = c;
    v1::ApplyCommandsResponse resp;
    grpc::Status st = edits->ApplyCommands(As("alice").get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
  };
  std::string chain = create(ChainProto(6));
  std::string loop = create(ChainProto(6));
  v1::Command link;
  link.mutable_link()->set_a(0);
  link.mutable_link()->set_b(5);
  apply(loop, link);
  std::string split = create(ChainProto(7));
  v1::Command remove;
  remove.mutable_remove()->add_nodes(3);
  apply(split, remove);
  // A star: three arms of two nodes around node 0, and a lone node.
  v1::Skeleton star;
  for (int i = 0; i <= 7; ++i) {
    v1::Node* n = star.add_nodes();
    n->set_id(i);
    n->mutable_position()->set_x(i);
    n->mutable_position()->set_y(i % 3);
    n->set_radius(0.25);
  }
  const int kArms[][2] = {{0, 1}, {1, 2}, {0, 3}, {3, 4}, {0, 5}, {5, 6}};
  for (const auto& arm : kArms) {
    v1::Link* l = star.add_links();
    l->set_a(arm[0]);
    l->set_b(arm[1]);
  }
  star.set_next_id(8);
  std::string starred = create(star);
  for (const std::string& id : {chain, loop, split, starred}) {
    v1::GetDocumentRequest get;
    get.set_id(id);
    v1::GetDocumentResponse resp;
    EXPECT_TRUE(docs->GetDocument(As("alice").get(), get, &resp).ok());
    out[id] = ListedCounts(resp.document());
  }
  return out;
}

std::map<std::string, std::string> Listed(TestServer& server) {
  v1::ListDocumentsResponse list;
  EXPECT_TRUE(server.documents()->ListDocuments(As("alice").get(), {}, &list).ok());
  std::map<std::string, std::string> out;
  for (const v1::Document& d : list.documents()) out[d.id()] = ListedCounts(d);
  return out;
}

// After a restart the documents not opened since are listed from their stored
// rows: with the counts of their latest revision, links and loops included,
// not only their nodes.
TEST_F(ProtocolTest, ListingAfterRestartHasEveryCount) {
  std::map<std::string, std::string> shapes = MakeShapes(server_);
  ASSERT_EQ(shapes.size(), 4u);
  EXPECT_EQ(Listed(server_), shapes);  // live documents
  server_.Restart();
  EXPECT_EQ(Listed(server_), shapes);  // stored rows
  server_.Restart();
  EXPECT_EQ(Listed(server_), shapes);
}

// A store written by schema 1 (rows with nodes only) is upgraded at start and
// its listing repaired before the first call: every count is right.
TEST(ProtocolUpgradeTest, ListingOfASchemaOneStoreIsRepairedAtStart) {
  TempDir dir;
  std::string data = dir.path() + "/data";
  std::map<std::string, std::string> shapes;
  {
    TestServer server(data);
    shapes = MakeShapes(server);
  }
  // The documents and revisions tables as schema 1 had them, and its version.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((data + "/skeletonlab.db").c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  int rc = sqlite3_exec(db, R"sql(
BEGIN;
CREATE TABLE documents_v1(
  id TEXT PRIMARY KEY, name TEXT NOT NULL, owner TEXT NOT NULL,
  create_time INTEGER NOT NULL, update_time INTEGER NOT NULL,
  revision INTEGER NOT NULL, mesh TEXT NOT NULL DEFAULT '', nodes INTEGER NOT NULL DEFAULT 0);
INSERT INTO documents_v1
  SELECT id, name, owner, create_time, update_time, revision, mesh, nodes FROM documents;
DROP TABLE documents;
ALTER TABLE documents_v1 RENAME TO documents;
ALTER TABLE revisions DROP COLUMN of_revision;
UPDATE meta SET value='1' WHERE key='schema_version';
COMMIT;
)sql",
                        nullptr, nullptr, &err);
  std::string message = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << message;
  TestServer server(data);
  EXPECT_EQ(Listed(server), shapes);
}

TEST_F(ProtocolTest, CopyAndPasteAcrossDocuments) {
  std::string a = CreateChain(3);
  std::string b = CreateChain(2);
  v1::ApplyCommandsRequest copy;
  copy.set_document(a);
  auto* c = copy.add_commands()->mutable_copy();
  c->add_nodes(0);
  c->add_nodes(1);
  c->add_nodes(2);
  c->set_source(0);
  v1::ApplyCommandsResponse resp;
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), copy, &resp).ok());
  v1::ApplyCommandsRequest paste;
  paste.set_document(b);
  paste.add_commands()->mutable_paste()->set_destination(1);
  ASSERT_TRUE(server_.edits()->ApplyCommands(As("alice").get(), paste, &resp).ok());
  EXPECT_EQ(Fetch(b).nodes_size(), 4);
  // Bob has copied nothing.
  EXPECT_EQ(server_.edits()->ApplyCommands(As("bob").get(), paste, &resp).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

}  // namespace
}  // namespace skeletonlab::testing

namespace skeletonlab::testing {
namespace {

// A closed cube [0, 4]^3 as OFF text.
std::string CubeOff() {
  return "OFF\n8 6 0\n"
         "0 0 0\n4 0 0\n4 4 0\n0 4 0\n0 0 4\n4 0 4\n4 4 4\n0 4 4\n"
         "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
}

TEST(MeshProtocolTest, UploadAttachFixExternalCheckAndDownload) {
  TestServer server;
  grpc::ClientContext uctx;
  v1::Mesh mesh;
  auto writer = server.meshes()->UploadMesh(&uctx, &mesh);
  v1::UploadMeshRequest up;
  up.mutable_header()->set_file_name("cube.off");
  up.set_chunk(CubeOff());
  ASSERT_TRUE(writer->Write(up));
  writer->WritesDone();
  grpc::Status st = writer->Finish();
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(mesh.faces(), 12u);  // quads triangulated
  EXPECT_TRUE(mesh.closed());
  EXPECT_FALSE(mesh.id().empty());

  // A chain from inside the cube to outside it.
  v1::CreateDocumentRequest cr;
  v1::Skeleton* s = cr.mutable_skeleton();
  for (int i = 0; i < 4; ++i) {
    v1::Node* n = s->add_nodes();
    n->set_id(i);
    n->mutable_position()->set_x(1 + 1.5 * i);  // 1, 2.5, 4, 5.5
    n->mutable_position()->set_y(2);
    n->mutable_position()->set_z(2);
    n->set_radius(0.1);
    if (i > 0) {
      v1::Link* l = s->add_links();
      l->set_a(i - 1);
      l->set_b(i);
    }
  }
  v1::Document doc;
  ASSERT_TRUE(server.documents()->CreateDocument(As("alice").get(), cr, &doc).ok());

  // Without a mesh, mesh operations are refused.
  v1::ApplyCommandsRequest fix;
  fix.set_document(doc.id());
  fix.add_commands()->mutable_fix_external();
  v1::ApplyCommandsResponse resp;
  st = server.edits()->ApplyCommands(As("alice").get(), fix, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(DetailOf(st).reason(), "NO_MESH");

  v1::AttachMeshRequest at;
  at.set_document(doc.id());
  at.set_mesh(mesh.id());
  v1::Mesh attached;
  ASSERT_TRUE(server.meshes()->AttachMesh(As("alice").get(), at, &attached).ok());

  v1::CheckDocumentRequest check;
  check.set_document(doc.id());
  v1::CheckReport report;
  ASSERT_TRUE(server.edits()->CheckDocument(As("alice").get(), check, &report).ok());
  EXPECT_TRUE(report.has_mesh());
  EXPECT_EQ(report.nodes_outside(), 2u);  // x = 4 (on the surface) and 5.5

  st = server.edits()->ApplyCommands(As("alice").get(), fix, &resp);
  ASSERT_TRUE(st.ok()) << st.error_message();
  ASSERT_TRUE(server.edits()->CheckDocument(As("alice").get(), check, &report).ok());
  EXPECT_EQ(report.nodes_outside(), 0u);

  grpc::ClientContext dctx;
  v1::GetMeshRequest dl;
  dl.set_document(doc.id());
  auto reader = server.meshes()->DownloadMesh(&dctx, dl);
  v1::MeshChunk chunk;
  std::size_t floats = 0, indices = 0;
  while (reader->Read(&chunk)) {
    floats += chunk.vertices_size();
    indices += chunk.faces_size();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(floats, 8u * 3);
  EXPECT_EQ(indices, 12u * 3);

  // A garbage mesh is refused with INVALID_ARGUMENT.
  grpc::ClientContext bctx;
  v1::Mesh bad;
  auto bw = server.meshes()->UploadMesh(&bctx, &bad);
  v1::UploadMeshRequest garbage;
  garbage.mutable_header()->set_file_name("broken.off");
  garbage.set_chunk("OFF\n3 1 0\n0 0 0\n1 0 0\n");
  bw->Write(garbage);
  bw->WritesDone();
  EXPECT_EQ(bw->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace skeletonlab::testing
