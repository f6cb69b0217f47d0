// One user cannot hurt the others: a long operation delays nobody else, a huge
// request costs what its size says, a call past its deadline commits nothing,
// and a store that refuses a commit (a full disk) leaves memory exactly as the
// acknowledged edits made it, and the store reopens to them.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "server_test_util.h"

namespace skeletonlab::testing {
namespace {

using Clock = std::chrono::steady_clock;

std::string CreateChain(TestServer& server, int n, const std::string& user = "alice") {
  v1::CreateDocumentRequest req;
  *req.mutable_skeleton() = ChainProto(n);
  v1::Document d;
  grpc::Status st = server.documents()->CreateDocument(As(user).get(), req, &d);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return d.id();
}

v1::ApplyCommandsRequest Smooth(const std::string& doc, std::uint32_t iterations) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  req.add_commands()->mutable_smooth()->set_iterations(iterations);
  return req;
}

v1::ApplyCommandsRequest Move(const std::string& doc, std::uint64_t node, double dx) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  v1::MoveOp* m = req.add_commands()->mutable_move();
  m->add_nodes(node);
  m->mutable_translation()->set_x(dx);
  return req;
}

std::uint64_t RevisionOf(TestServer& server, const std::string& doc) {
  v1::GetDocumentRequest req;
  req.set_id(doc);
  v1::GetDocumentResponse r;
  grpc::Status st = server.documents()->GetDocument(As("alice").get(), req, &r);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return r.revision();
}

// A smooth that would run for minutes holds one document; while it runs,
// every other call (reads and writes of that document that need not wait for
// it, and everything on another document) is answered. Then the long call is
// cancelled by its client and commits nothing.
TEST(IsolationTest, ALongOperationDelaysNobodyElseAndStopsWhenCancelled) {
  TestServer server;
  const std::string busy = CreateChain(server, 50000);
  const std::string other = CreateChain(server, 100);
  std::atomic<bool> long_done{false};
  grpc::ClientContext long_ctx;
  long_ctx.AddMetadata("x-skeletonlab-user", "alice");
  grpc::Status long_status;
  auto long_start = Clock::now();
  std::thread runner([&] {
    v1::ApplyCommandsResponse resp;
    long_status = server.edits()->ApplyCommands(&long_ctx, Smooth(busy, 10000), &resp);
    long_done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  // Reads of the busy document: its last committed state.
  v1::GetDocumentRequest get;
  get.set_id(busy);
  v1::GetDocumentResponse got;
  ASSERT_TRUE(server.documents()->GetDocument(As("bob").get(), get, &got).ok());
  EXPECT_EQ(got.revision(), 0u);
  v1::ListCommentsRequest lc;
  lc.set_document(busy);
  v1::ListCommentsResponse comments;
  ASSERT_TRUE(server.collaboration()->ListComments(As("bob").get(), lc, &comments).ok());
  v1::ListPresenceRequest lp;
  lp.set_document(busy);
  v1::PresenceUpdate presence;
  ASSERT_TRUE(server.collaboration()->ListPresence(As("bob").get(), lp, &presence).ok());
  v1::ListDocumentsRequest ld;
  v1::ListDocumentsResponse listing;
  ASSERT_TRUE(server.documents()->ListDocuments(As("bob").get(), ld, &listing).ok());
  // Everything on another document: reads, a selection, an edit, an undo.
  get.set_id(other);
  ASSERT_TRUE(server.documents()->GetDocument(As("bob").get(), get, &got).ok());
  v1::SetSelectionRequest sel;
  sel.set_document(other);
  sel.add_nodes(3);
  v1::Selection selection;
  ASSERT_TRUE(server.collaboration()->SetSelection(As("bob").get(), sel, &selection).ok());
  v1::ApplyCommandsResponse moved;
  ASSERT_TRUE(server.edits()->ApplyCommands(As("bob").get(), Move(other, 3, 1.0), &moved).ok());
  v1::UndoRequest undo;
  undo.set_document(other);
  v1::UndoResponse undone;
  ASSERT_TRUE(server.edits()->Undo(As("bob").get(), undo, &undone).ok());
  // A new connection is served too.
  auto fresh = server.server().InProcessChannel();
  ASSERT_TRUE(v1::DocumentService::NewStub(fresh)->GetDocument(As("carol").get(), get, &got).ok());
  // All of that happened while the smooth still ran.
  EXPECT_FALSE(long_done.load()) << "the smooth ended before the others were served";

  long_ctx.TryCancel();
  runner.join();
  auto stopped_after = Clock::now() - long_start;
  EXPECT_EQ(long_status.error_code(), grpc::StatusCode::CANCELLED) << long_status.error_message();
  // The server stops the work itself (it polls for cancellation), so the
  // document is free again soon and nothing was committed.
  v1::ApplyCommandsResponse after;
  ASSERT_TRUE(server.edits()->ApplyCommands(As("alice").get(), Move(busy, 5, 1.0), &after).ok());
  EXPECT_EQ(after.revision(), 1u) << "the cancelled smooth committed";
  EXPECT_LT(stopped_after, std::chrono::seconds(60));
}

// A call whose deadline passes while it computes commits nothing, and a call
// that waited for its document past its deadline does not run.
TEST(IsolationTest, ACallPastItsDeadlineCommitsNothing) {
  TestServer server;
  const std::string doc = CreateChain(server, 20000);
  grpc::ClientContext ctx;
  ctx.AddMetadata("x-skeletonlab-user", "alice");
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
  v1::ApplyCommandsResponse resp;
  grpc::Status st = server.edits()->ApplyCommands(&ctx, Smooth(doc, 10000), &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // A move queued behind the smooth: it runs once the smooth stopped, and it
  // is the document's first revision.
  v1::ApplyCommandsResponse moved;
  ASSERT_TRUE(server.edits()->ApplyCommands(As("alice").get(), Move(doc, 7, 1.0), &moved).ok());
  EXPECT_EQ(moved.revision(), 1u);
  EXPECT_EQ(RevisionOf(server, doc), 1u);
}

// Two million unknown ids, inside every size limit: refused in linear time,
// with a message of bounded length that still counts them all.
TEST(IsolationTest, MillionsOfUnknownIdsAreRefusedInLinearTime) {
  TestServer server;
  const std::string doc = CreateChain(server, 1000);
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  v1::MoveOp* m = req.add_commands()->mutable_move();
  for (std::uint64_t i = 0; i < 2'000'000; ++i) m->add_nodes(1'000'000 + i);
  m->mutable_translation()->set_x(1);
  grpc::ClientContext ctx;
  ctx.AddMetadata("x-skeletonlab-user", "alice");
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::ApplyCommandsResponse resp;
  grpc::Status st = server.edits()->ApplyCommands(&ctx, req, &resp);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND) << st.error_message();
  EXPECT_EQ(DetailOf(st).reason(), "UNKNOWN_NODE");
  EXPECT_LT(st.error_message().size(), 2000u);
  EXPECT_NE(st.error_message().find("and 1999980 more"), std::string::npos) << st.error_message();
  EXPECT_EQ(RevisionOf(server, doc), 0u);
}

// The CPU budget: a call asking for pathological work is refused with
// RESOURCE_EXHAUSTED (CPU_BUDGET) and commits nothing.
TEST(IsolationTest, PathologicalParametersRunIntoTheCpuBudget) {
  TempDir dir;
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.data_dir = dir.path();
  o.limits.max_call_cpu_seconds = 0.3;
  auto started = server::SkeletonLabServer::Start(o);
  ASSERT_TRUE(started.ok()) << started.status().ToString();
  auto channel = (*started)->InProcessChannel();
  auto documents = v1::DocumentService::NewStub(channel);
  auto edits = v1::EditService::NewStub(channel);
  v1::CreateDocumentRequest create;
  *create.mutable_skeleton() = ChainProto(20000);
  v1::Document d;
  ASSERT_TRUE(documents->CreateDocument(As("alice").get(), create, &d).ok());
  v1::ApplyCommandsResponse resp;
  grpc::Status st = edits->ApplyCommands(As("alice").get(), Smooth(d.id(), 10000), &resp);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_EQ(DetailOf(st).reason(), "CPU_BUDGET");
  EXPECT_NE(st.error_message().find("nothing was committed"), std::string::npos);
  // Ordinary work is not affected.
  ASSERT_TRUE(edits->ApplyCommands(As("alice").get(), Move(d.id(), 1, 1.0), &resp).ok());
  EXPECT_EQ(resp.revision(), 1u);
  (*started)->Shutdown(1);
}

// Undo history held in memory has a byte budget: older steps' edits leave
// memory and come back from the store when undone, so that every step still
// undoes exactly, before and after a restart.
TEST(IsolationTest, UndoStepsBeyondTheMemoryBudgetComeBackFromTheStore) {
  TempDir dir;
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.data_dir = dir.path();
  o.max_history_bytes = 64u << 10;  // a few steps of 200 moved nodes
  for (int round = 0; round < 2; ++round) {
    auto started = server::SkeletonLabServer::Start(o);
    ASSERT_TRUE(started.ok()) << started.status().ToString();
    auto channel = (*started)->InProcessChannel();
    auto documents = v1::DocumentService::NewStub(channel);
    auto edits = v1::EditService::NewStub(channel);
    static std::string doc;
    const int steps = 30;
    if (round == 0) {
      v1::CreateDocumentRequest create;
      *create.mutable_skeleton() = ChainProto(400);
      v1::Document d;
      ASSERT_TRUE(documents->CreateDocument(As("alice").get(), create, &d).ok());
      doc = d.id();
      for (int i = 0; i < steps; ++i) {
        v1::ApplyCommandsRequest req;
        req.set_document(doc);
        v1::MoveOp* m = req.add_commands()->mutable_move();
        for (int n = 0; n < 200; ++n) m->add_nodes(static_cast<std::uint64_t>((n + i) % 400));
        m->mutable_translation()->set_y(1.0 + i);
        v1::ApplyCommandsResponse resp;
        ASSERT_TRUE(edits->ApplyCommands(As("alice").get(), req, &resp).ok());
      }
      // Half the steps now, the other half after a restart.
      for (int i = 0; i < steps / 2; ++i) {
        v1::UndoRequest undo;
        undo.set_document(doc);
        v1::UndoResponse u;
        grpc::Status st = edits->Undo(As("alice").get(), undo, &u);
        ASSERT_TRUE(st.ok()) << "undo " << i << ": " << st.error_message();
      }
    } else {
      for (int i = steps / 2; i < steps; ++i) {
        v1::UndoRequest undo;
        undo.set_document(doc);
        v1::UndoResponse u;
        grpc::Status st = edits->Undo(As("alice").get(), undo, &u);
        ASSERT_TRUE(st.ok()) << "undo " << i << " after the restart: " << st.error_message();
      }
      v1::GetDocumentRequest get;
      get.set_id(doc);
      get.set_view(v1::FULL);
      v1::GetDocumentResponse r;
      ASSERT_TRUE(documents->GetDocument(As("alice").get(), get, &r).ok());
      for (const v1::Node& n : r.skeleton().nodes()) {
        ASSERT_DOUBLE_EQ(n.position().y(), 0.0) << "node " << n.id();
        ASSERT_DOUBLE_EQ(n.position().x(), static_cast<double>(n.id()));
      }
    }
    (*started)->Shutdown(1);
  }
}

// The server's history budget is shared among the loaded documents: with a
// total far below what they hold, every document's steps still undo exactly.
TEST(IsolationTest, TheServersHistoryBudgetIsSharedAndEveryStepStillUndoes) {
  TempDir dir;
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.data_dir = dir.path();
  o.max_server_history_bytes = 128u << 10;
  auto started = server::SkeletonLabServer::Start(o);
  ASSERT_TRUE(started.ok()) << started.status().ToString();
  auto channel = (*started)->InProcessChannel();
  auto documents = v1::DocumentService::NewStub(channel);
  auto edits = v1::EditService::NewStub(channel);
  std::vector<std::string> docs;
  for (int k = 0; k < 4; ++k) {
    v1::CreateDocumentRequest create;
    *create.mutable_skeleton() = ChainProto(300);
    v1::Document d;
    ASSERT_TRUE(documents->CreateDocument(As("alice").get(), create, &d).ok());
    docs.push_back(d.id());
  }
  for (int i = 0; i < 12; ++i) {
    for (const std::string& doc : docs) {
      v1::ApplyCommandsRequest req;
      req.set_document(doc);
      v1::MoveOp* m = req.add_commands()->mutable_move();
      for (int n = 0; n < 300; ++n) m->add_nodes(static_cast<std::uint64_t>(n));
      m->mutable_translation()->set_z(1.0);
      v1::ApplyCommandsResponse resp;
      ASSERT_TRUE(edits->ApplyCommands(As("alice").get(), req, &resp).ok());
    }
  }
  for (const std::string& doc : docs) {
    for (int i = 0; i < 12; ++i) {
      v1::UndoRequest undo;
      undo.set_document(doc);
      v1::UndoResponse u;
      grpc::Status st = edits->Undo(As("alice").get(), undo, &u);
      ASSERT_TRUE(st.ok()) << doc << " undo " << i << ": " << st.error_message();
    }
    v1::GetDocumentRequest get;
    get.set_id(doc);
    get.set_view(v1::FULL);
    v1::GetDocumentResponse r;
    ASSERT_TRUE(documents->GetDocument(As("alice").get(), get, &r).ok());
    for (const v1::Node& n : r.skeleton().nodes()) ASSERT_DOUBLE_EQ(n.position().z(), 0.0);
  }
  (*started)->Shutdown(1);
}

// The hostile-request suite: for every unary call, malformed and oversized
// requests and their neighbours. Each is refused with its code (never
// INTERNAL or UNKNOWN), changes nothing, and leaves the server serving an
// edit of another document at once.
TEST(HostileRequestTest, EveryUnaryCallRefusesItsHostileCasesAndChangesNothing) {
  TestServer server;
  const std::string doc = CreateChain(server, 50);
  const std::string other = CreateChain(server, 10);
  const std::string long_text(100000, 'x');
  const std::string bad_utf8 = "caf\xe9";
  constexpr std::uint64_t kMax = ~std::uint64_t{0};
  using Code = grpc::StatusCode;
  struct Case {
    const char* name;
    std::function<grpc::Status()> call;
    std::vector<Code> codes;
  };
  auto apply = [&](const std::function<void(v1::ApplyCommandsRequest*)>& fill) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc);
    fill(&req);
    v1::ApplyCommandsResponse resp;
    return server.edits()->ApplyCommands(As("alice").get(), req, &resp);
  };
  std::vector<Case> cases = {
      {"GetDocument: a 100 000-character id", [&] {
         v1::GetDocumentRequest r; r.set_id(long_text); v1::GetDocumentResponse o;
         return server.documents()->GetDocument(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"GetDocument: revision 2^64-1", [&] {
         v1::GetDocumentRequest r; r.set_id(doc); r.set_revision(kMax); v1::GetDocumentResponse o;
         return server.documents()->GetDocument(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"ListDocuments: the largest page and a huge token", [&] {
         v1::ListDocumentsRequest r; r.set_page_size(0xffffffffu); r.set_page_token(long_text);
         v1::ListDocumentsResponse o;
         return server.documents()->ListDocuments(As("alice").get(), r, &o); }, {Code::OK}},
      {"RenameDocument: 100 000 characters", [&] {
         v1::RenameDocumentRequest r; r.set_id(doc); r.set_name(long_text); v1::Document o;
         return server.documents()->RenameDocument(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"RenameDocument: not UTF-8", [&] {
         v1::RenameDocumentRequest r; r.set_id(doc); r.set_name(bad_utf8); v1::Document o;
         return server.documents()->RenameDocument(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"DeleteDocument: unknown", [&] {
         v1::DeleteDocumentRequest r; r.set_id("nosuchdoc"); v1::DeleteDocumentResponse o;
         return server.documents()->DeleteDocument(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"ShareDocument: a 100 000-character user", [&] {
         v1::ShareDocumentRequest r; r.set_id(doc); r.set_user(long_text); r.set_role("viewer");
         v1::ShareDocumentResponse o;
         return server.documents()->ShareDocument(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"ShareDocument: an unknown role", [&] {
         v1::ShareDocumentRequest r; r.set_id(doc); r.set_user("bob"); r.set_role(long_text);
         v1::ShareDocumentResponse o;
         return server.documents()->ShareDocument(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"CreateDocument: a link to a node it lacks", [&] {
         v1::CreateDocumentRequest r; *r.mutable_skeleton() = ChainProto(3);
         v1::Link* l = r.mutable_skeleton()->add_links(); l->set_a(0); l->set_b(kMax);
         v1::Document o;
         return server.documents()->CreateDocument(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT, Code::RESOURCE_EXHAUSTED}},
      {"CreateDocument: a position that is not a number", [&] {
         v1::CreateDocumentRequest r; *r.mutable_skeleton() = ChainProto(3);
         r.mutable_skeleton()->mutable_nodes(1)->mutable_position()->set_y(std::nan(""));
         v1::Document o;
         return server.documents()->CreateDocument(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"ApplyCommands: one command more than the batch limit", [&] {
         return apply([](v1::ApplyCommandsRequest* r) {
           for (int i = 0; i < 10001; ++i) r->add_commands()->mutable_move()->add_nodes(1); }); },
       {Code::RESOURCE_EXHAUSTED}},
      {"ApplyCommands: 200 000 unknown ids", [&] {
         return apply([](v1::ApplyCommandsRequest* r) {
           v1::MoveOp* m = r->add_commands()->mutable_move();
           for (std::uint64_t i = 0; i < 200000; ++i) m->add_nodes(kMax - i);
           m->mutable_translation()->set_x(1); }); }, {Code::NOT_FOUND}},
      {"ApplyCommands: a command with no operation", [&] {
         return apply([](v1::ApplyCommandsRequest* r) { r->add_commands(); }); },
       {Code::INVALID_ARGUMENT}},
      {"ApplyCommands: expected revision 2^64-1", [&] {
         return apply([](v1::ApplyCommandsRequest* r) {
           r->set_expected_revision(kMax);
           r->add_commands()->mutable_move()->add_nodes(1); }); }, {Code::ABORTED}},
      {"ApplyCommands: 2^32-1 smoothing iterations", [&] {
         return apply([](v1::ApplyCommandsRequest* r) {
           r->add_commands()->mutable_smooth()->set_iterations(0xffffffffu); }); },
       {Code::INVALID_ARGUMENT}},
      {"ApplyCommands: resample to 1e300 percent", [&] {
         return apply([](v1::ApplyCommandsRequest* r) {
           v1::ResampleOp* op = r->add_commands()->mutable_resample();
           op->set_all(true); op->set_percentage(1e300); }); },
       {Code::INVALID_ARGUMENT, Code::RESOURCE_EXHAUSTED}},
      {"ApplyCommands: a move by infinity", [&] {
         return apply([](v1::ApplyCommandsRequest* r) {
           v1::MoveOp* m = r->add_commands()->mutable_move();
           m->add_nodes(2); m->mutable_translation()->set_z(HUGE_VAL); }); },
       {Code::INVALID_ARGUMENT}},
      {"Undo: expected revision 2^64-1", [&] {
         v1::UndoRequest r; r.set_document(doc); r.set_expected_revision(kMax); v1::UndoResponse o;
         return server.edits()->Undo(As("alice").get(), r, &o); }, {Code::ABORTED}},
      {"Redo: nothing to redo", [&] {
         v1::UndoRequest r; r.set_document(doc); v1::UndoResponse o;
         return server.edits()->Redo(As("alice").get(), r, &o); }, {Code::FAILED_PRECONDITION}},
      {"CheckDocument: revision 2^64-1", [&] {
         v1::CheckDocumentRequest r; r.set_document(doc); r.set_revision(kMax); v1::CheckReport o;
         return server.edits()->CheckDocument(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"ListRevisions: a token that is not a revision", [&] {
         v1::ListRevisionsRequest r; r.set_document(doc); r.set_page_token(long_text);
         v1::ListRevisionsResponse o;
         return server.history()->ListRevisions(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"RestoreRevision: revision 2^64-1", [&] {
         v1::RestoreRevisionRequest r; r.set_document(doc); r.set_revision(kMax);
         v1::RestoreRevisionResponse o;
         return server.history()->RestoreRevision(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"SetSelection: several targets", [&] {
         v1::SetSelectionRequest r; r.set_document(doc); r.add_nodes(1); r.set_all(true);
         v1::Selection o;
         return server.collaboration()->SetSelection(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"SetSelection: 200 000 unknown nodes", [&] {
         v1::SetSelectionRequest r; r.set_document(doc);
         for (std::uint64_t i = 0; i < 200000; ++i) r.add_nodes(kMax - i);
         v1::Selection o;
         return server.collaboration()->SetSelection(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"AddComment: 100 000 characters", [&] {
         v1::AddCommentRequest r; r.set_document(doc); r.set_text(long_text); v1::Comment o;
         return server.collaboration()->AddComment(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"AddComment: node 2^64-1", [&] {
         v1::AddCommentRequest r; r.set_document(doc); r.set_text("here"); r.set_node(kMax);
         v1::Comment o;
         return server.collaboration()->AddComment(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"AddComment: not UTF-8", [&] {
         v1::AddCommentRequest r; r.set_document(doc); r.set_text(bad_utf8); v1::Comment o;
         return server.collaboration()->AddComment(As("alice").get(), r, &o); }, {Code::INVALID_ARGUMENT}},
      {"EditComment: unknown", [&] {
         v1::EditCommentRequest r; r.set_document(doc); r.set_comment(long_text); r.set_text("t");
         v1::Comment o;
         return server.collaboration()->EditComment(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"ResolveComment: unknown", [&] {
         v1::ResolveCommentRequest r; r.set_document(doc); r.set_comment("c999999"); r.set_resolved(true);
         v1::Comment o;
         return server.collaboration()->ResolveComment(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"DeleteComment: unknown", [&] {
         v1::DeleteCommentRequest r; r.set_document(doc); r.set_comment("c999999");
         v1::DeleteCommentResponse o;
         return server.collaboration()->DeleteComment(As("alice").get(), r, &o); }, {Code::NOT_FOUND}},
      {"GetMesh: unknown", [&] {
         v1::GetMeshRequest r; r.set_mesh(long_text); v1::Mesh o;
         return server.meshes()->GetMesh(As("alice").get(), r, &o); }, {Code::NOT_FOUND, Code::INVALID_ARGUMENT}},
      {"AttachMesh: unknown", [&] {
         v1::AttachMeshRequest r; r.set_document(doc); r.set_mesh(long_text); v1::Mesh o;
         return server.meshes()->AttachMesh(As("alice").get(), r, &o); }, {Code::NOT_FOUND, Code::INVALID_ARGUMENT}},
  };
  std::uint64_t other_revision = 0;
  for (const Case& c : cases) {
    grpc::Status st = c.call();
    EXPECT_NE(std::find(c.codes.begin(), c.codes.end(), st.error_code()), c.codes.end())
        << c.name << ": code " << st.error_code() << " " << st.error_message();
    EXPECT_LT(st.error_message().size(), 4096u) << c.name;
    EXPECT_EQ(RevisionOf(server, doc), 0u) << c.name << " changed the document";
    v1::ListCommentsRequest lc;
    lc.set_document(doc);
    v1::ListCommentsResponse comments;
    ASSERT_TRUE(server.collaboration()->ListComments(As("alice").get(), lc, &comments).ok());
    EXPECT_EQ(comments.comments_size(), 0) << c.name;
    // Still serving: an edit of another document, at once.
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-skeletonlab-user", "alice");
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
    v1::ApplyCommandsResponse moved;
    ASSERT_TRUE(server.edits()->ApplyCommands(&ctx, Move(other, 1, 1.0), &moved).ok()) << c.name;
    EXPECT_EQ(moved.revision(), ++other_revision) << c.name;
  }
}

// A small filesystem of our own that fills up under several writers.
class FullDisk {
 public:
  explicit FullDisk(std::size_t bytes) {
    if (geteuid() != 0) return;
    std::string opts = "size=" + std::to_string(bytes);
    mounted_ = mount("tmpfs", dir_.path().c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~FullDisk() {
    if (mounted_) umount2(dir_.path().c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  std::string path(const std::string& name) const { return dir_.path() + "/" + name; }
  // Fills what is left but `keep` bytes with a file.
  void Fill(std::size_t keep) {
    std::filesystem::space_info sp = std::filesystem::space(dir_.path());
    std::size_t n = sp.available > keep ? sp.available - keep : 0;
    std::ofstream f(path("filler"), std::ios::binary);
    std::string block(4096, 'x');
    for (std::size_t i = 0; i < n / block.size(); ++i) f.write(block.data(), block.size());
  }
  void Free() { std::filesystem::remove(path("filler")); }

 private:
  TempDir dir_;
  bool mounted_ = false;
};

TEST(FullDiskTest, RefusedEditsChangeNothingAndTheStoreReopensToEveryAcknowledgedOne) {
  FullDisk disk(24u << 20);
  if (!disk.mounted()) GTEST_SKIP() << "needs root to mount a small tmpfs";
  std::filesystem::create_directories(disk.path("data"));
  auto server = std::make_unique<TestServer>(disk.path("data"));
  const std::string doc = CreateChain(*server, 2000);
  disk.Fill(256u << 10);

  // Four writers move their own nodes until the store has refused each of
  // them a few times. acked[node] is the sum of the acknowledged moves.
  std::mutex mu;
  std::map<std::uint64_t, double> acked;
  std::atomic<int> acknowledged{0};
  std::atomic<bool> wrong_code{false};
  std::atomic<int> acked_by[4] = {0, 0, 0, 0};
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w) {
    writers.emplace_back([&, w] {
      const std::string user = "writer" + std::to_string(w);
      int refused = 0;
      for (int i = 0; refused < 5 && i < 100000; ++i) {
        std::uint64_t node = 10 + static_cast<std::uint64_t>(w) * 100 + static_cast<std::uint64_t>(i % 50);
        // A large radius change too, so that records are big and fill the disk.
        v1::ApplyCommandsRequest req = Move(doc, node, 0.25);
        v1::ApplyCommandsResponse resp;
        grpc::Status st = server->edits()->ApplyCommands(As(user).get(), req, &resp);
        if (st.ok()) {
          std::lock_guard lock(mu);
          acked[node] += 0.25;
          ++acknowledged;
          ++acked_by[w];
        } else {
          if (st.error_code() != grpc::StatusCode::UNAVAILABLE) wrong_code = true;
          ++refused;
        }
      }
    });
  }
  for (auto& t : writers) t.join();
  EXPECT_FALSE(wrong_code.load()) << "a refused commit answers UNAVAILABLE";
  ASSERT_GT(acknowledged.load(), 0);

  auto check = [&](const char* when) {
    v1::GetDocumentRequest get;
    get.set_id(doc);
    get.set_view(v1::FULL);
    v1::GetDocumentResponse r;
    ASSERT_TRUE(server->documents()->GetDocument(As("alice").get(), get, &r).ok()) << when;
    EXPECT_EQ(r.revision(), static_cast<std::uint64_t>(acknowledged.load())) << when;
    for (const v1::Node& n : r.skeleton().nodes()) {
      double expected = static_cast<double>(n.id()) + (acked.count(n.id()) ? acked[n.id()] : 0.0);
      ASSERT_DOUBLE_EQ(n.position().x(), expected) << when << ": node " << n.id();
    }
  };
  // In memory: exactly the acknowledged edits.
  check("in memory, disk full");
  // Room again: edits go on, and a restart finds every acknowledged edit.
  disk.Free();
  v1::ApplyCommandsResponse resp;
  ASSERT_TRUE(server->edits()->ApplyCommands(As("writer0").get(), Move(doc, 5, 1.0), &resp).ok());
  acked[5] += 1.0;
  ++acknowledged;
  ++acked_by[0];
  check("in memory, disk freed");
  server->Restart();
  check("after a restart");
  // Every writer's undo still works on what they committed.
  for (int w = 0; w < 4; ++w) {
    if (acked_by[w] == 0) continue;
    v1::UndoRequest undo;
    undo.set_document(doc);
    v1::UndoResponse u;
    grpc::Status st = server->edits()->Undo(As("writer" + std::to_string(w)).get(), undo, &u);
    EXPECT_TRUE(st.ok()) << "writer" << w << ": " << st.error_message();
  }
}

}  // namespace
}  // namespace skeletonlab::testing
