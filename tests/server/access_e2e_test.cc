// Access control end to end, through the real server process with an auth
// file: the full matrix (no token, bad token, owner, editor, viewer, stranger)
// for every method of every service; sharing and revoking (a revoked user's
// watch ends, presence drops them, they get NOT_FOUND); meshes visible only to
// their uploaders; the user-name metadata ignored; users added and removed
// while the server runs; one log line per call that never holds a token.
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

enum Role { kNoToken, kBadToken, kOwner, kEditor, kViewer, kStranger };
constexpr Role kRoles[] = {kNoToken, kBadToken, kOwner, kEditor, kViewer, kStranger};
const char* RoleName(Role r) {
  static const char* kNames[] = {"no token", "bad token", "owner", "editor", "viewer", "stranger"};
  return kNames[r];
}
const char* UserOf(Role r) {
  static const char* kUsers[] = {"", "", "olivia", "eddie", "vera", "sam"};
  return kUsers[r];
}

// What each authenticated role gets; no token and a bad token always get
// UNAUTHENTICATED.
struct Expect {
  StatusCode owner, editor, viewer, stranger;
  StatusCode For(Role r) const {
    switch (r) {
      case kOwner:
        return owner;
      case kEditor:
        return editor;
      case kViewer:
        return viewer;
      case kStranger:
        return stranger;
      default:
        return StatusCode::UNAUTHENTICATED;
    }
  }
};
constexpr StatusCode OK = StatusCode::OK;
constexpr StatusCode NF = StatusCode::NOT_FOUND;
constexpr StatusCode PD = StatusCode::PERMISSION_DENIED;
constexpr Expect kReaders{OK, OK, OK, NF};  // anyone who can see the document
constexpr Expect kEditors{OK, OK, PD, NF};  // owner and editors
constexpr Expect kOwnerOnly{OK, PD, PD, NF};
constexpr Expect kAnyone{OK, OK, OK, OK};    // every authenticated user
constexpr Expect kUploader{OK, NF, NF, NF};  // a mesh by id: only who uploaded it

class AccessTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    auth_ = dir_->path() + "/users";
    for (Role r : {kOwner, kEditor, kViewer, kStranger})
      tokens_[r] = AddUserToken(auth_, UserOf(r));
    // A well-formed token of a real user with a wrong secret.
    std::string owner = tokens_[kOwner];
    tokens_[kBadToken] = owner.substr(0, owner.rfind('.') + 1) + std::string(43, 'A');
    server_ = new ServerProcess(dir_->path(), {"--auth-file", auth_});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }

  std::unique_ptr<grpc::ClientContext> Ctx(Role r) {
    return WithToken(r == kNoToken ? std::string() : tokens_[r]);
  }
  std::unique_ptr<v1::DocumentService::Stub> Docs() {
    return v1::DocumentService::NewStub(server_->channel());
  }
  std::unique_ptr<v1::EditService::Stub> Edits() {
    return v1::EditService::NewStub(server_->channel());
  }
  std::unique_ptr<v1::HistoryService::Stub> History() {
    return v1::HistoryService::NewStub(server_->channel());
  }
  std::unique_ptr<v1::CollaborationService::Stub> Collab() {
    return v1::CollaborationService::NewStub(server_->channel());
  }
  std::unique_ptr<v1::MeshService::Stub> Meshes() {
    return v1::MeshService::NewStub(server_->channel());
  }

  // A chain document of the owner, shared with the editor and the viewer.
  std::string SharedDocument(int nodes = 6) {
    v1::CreateDocumentRequest req;
    req.set_name("shared");
    *req.mutable_skeleton() = ChainProto(nodes);
    v1::Document d;
    grpc::Status st = Docs()->CreateDocument(Ctx(kOwner).get(), req, &d);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_TRUE(Share(d.id(), UserOf(kEditor), "editor").ok());
    EXPECT_TRUE(Share(d.id(), UserOf(kViewer), "viewer").ok());
    return d.id();
  }
  grpc::Status Share(const std::string& doc, const std::string& user, const std::string& role,
                     Role as = kOwner, v1::ShareDocumentResponse* out = nullptr) {
    v1::ShareDocumentRequest req;
    req.set_id(doc);
    req.set_user(user);
    req.set_role(role);
    v1::ShareDocumentResponse resp;
    grpc::Status st = Docs()->ShareDocument(Ctx(as).get(), req, &resp);
    if (out) *out = resp;
    return st;
  }
  // The document as the owner sees it (revision and skeleton).
  std::string Fingerprint(const std::string& doc) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    req.set_view(v1::FULL);
    v1::GetDocumentResponse resp;
    grpc::Status st = Docs()->GetDocument(Ctx(kOwner).get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return std::to_string(resp.revision()) + "|" + resp.document().name() + "|" +
           resp.skeleton().SerializeAsString();
  }
  grpc::Status Upload(Role r, const std::string& off, v1::Mesh* out = nullptr) {
    v1::Mesh mesh;
    auto ctx = Ctx(r);
    auto writer = Meshes()->UploadMesh(ctx.get(), &mesh);
    v1::UploadMeshRequest first;
    first.mutable_header()->set_file_name("tube.off");
    first.mutable_header()->set_size(off.size());
    first.set_chunk(off);
    writer->Write(first);
    writer->WritesDone();
    grpc::Status st = writer->Finish();
    if (out) *out = mesh;
    return st;
  }
  // A move of a node of the role's own (1 for the owner, 2 for the editor, ...),
  // so that everyone's undo steps stay independent.
  v1::ApplyCommandsRequest MoveRequest(const std::string& doc, bool validate_only = false,
                                       Role r = kOwner) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc);
    req.set_validate_only(validate_only);
    auto* m = req.add_commands()->mutable_move();
    m->add_nodes(r == kOwner ? 1 : r == kEditor ? 2 : r == kViewer ? 3 : 4);
    m->mutable_translation()->set_z(0.125);
    return req;
  }

  // Runs `call` for every role and checks the codes. For a role that is
  // refused, the document must be unchanged.
  void Matrix(const std::string& method, const std::string& doc, const Expect& expect,
              const std::function<grpc::Status(Role)>& call) {
    for (Role r : kRoles) {
      std::string before = doc.empty() ? "" : Fingerprint(doc);
      grpc::Status st = call(r);
      EXPECT_EQ(st.error_code(), expect.For(r))
          << method << " as " << RoleName(r) << ": " << st.error_message();
      if (!st.ok() && !doc.empty()) {
        EXPECT_EQ(Fingerprint(doc), before) << method << " as " << RoleName(r) << " changed it";
      }
      if (st.error_code() == StatusCode::NOT_FOUND && r == kStranger && !doc.empty()) {
        EXPECT_EQ(st.error_message().find("olivia"), std::string::npos)
            << "a stranger's refusal names the owner";
      }
    }
  }

  static TempDir* dir_;
  static std::string auth_;
  static std::map<Role, std::string> tokens_;
  static ServerProcess* server_;
};

TempDir* AccessTest::dir_ = nullptr;
std::string AccessTest::auth_;
std::map<Role, std::string> AccessTest::tokens_;
ServerProcess* AccessTest::server_ = nullptr;

TEST_F(AccessTest, DocumentServiceMatrix) {
  std::string doc = SharedDocument();
  Matrix("CreateDocument", "", kAnyone, [&](Role r) {
    v1::CreateDocumentRequest req;
    *req.mutable_skeleton() = ChainProto(2);
    v1::Document d;
    grpc::Status st = Docs()->CreateDocument(Ctx(r).get(), req, &d);
    if (st.ok()) {
      EXPECT_EQ(d.owner(), UserOf(r));
      EXPECT_EQ(d.role(), "owner");
    }
    return st;
  });
  Matrix("GetDocument", doc, kReaders, [&](Role r) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    req.set_view(v1::FULL);
    v1::GetDocumentResponse resp;
    grpc::Status st = Docs()->GetDocument(Ctx(r).get(), req, &resp);
    if (st.ok()) {
      EXPECT_EQ(resp.document().role(), r == kOwner ? "owner" : r == kEditor ? "editor" : "viewer");
      EXPECT_EQ(resp.skeleton().nodes_size(), 6);
      // Only the owner sees whom it is shared with.
      EXPECT_EQ(resp.document().shares_size(), r == kOwner ? 2 : 0);
    }
    return st;
  });
  Matrix("GetDocument at a past revision", doc, kReaders, [&](Role r) {
    v1::GetDocumentRequest req;
    req.set_id(doc);
    req.set_revision(0);
    v1::GetDocumentResponse resp;
    return Docs()->GetDocument(Ctx(r).get(), req, &resp);
  });
  Matrix("ListDocuments", doc, kAnyone, [&](Role r) {
    v1::ListDocumentsRequest req;
    req.set_page_size(1000);
    v1::ListDocumentsResponse resp;
    grpc::Status st = Docs()->ListDocuments(Ctx(r).get(), req, &resp);
    if (st.ok()) {
      bool listed = false;
      for (const auto& d : resp.documents()) {
        if (d.id() == doc) {
          listed = true;
          EXPECT_EQ(d.role(), r == kOwner ? "owner" : r == kEditor ? "editor" : "viewer");
        }
        // Every listed document is the caller's or shared with them.
        EXPECT_FALSE(d.role().empty()) << d.id();
        if (d.role() == "owner") {
          EXPECT_EQ(d.owner(), UserOf(r));
        }
      }
      EXPECT_EQ(listed, r != kStranger) << RoleName(r);
    }
    return st;
  });
  Matrix("RenameDocument", doc, kEditors, [&](Role r) {
    v1::RenameDocumentRequest req;
    req.set_id(doc);
    req.set_name(std::string("renamed by ") + RoleName(r));
    v1::Document d;
    return Docs()->RenameDocument(Ctx(r).get(), req, &d);
  });
  Matrix("ShareDocument", doc, kOwnerOnly,
         [&](Role r) { return Share(doc, UserOf(kViewer), "viewer", r); });
  Matrix("ExportDocument", doc, kReaders, [&](Role r) {
    v1::ExportDocumentRequest req;
    req.set_id(doc);
    req.set_format(v1::SKEL);
    auto ctx = Ctx(r);
    auto reader = Docs()->ExportDocument(ctx.get(), req);
    v1::ExportDocumentResponse chunk;
    std::string data;
    while (reader->Read(&chunk)) data += chunk.chunk();
    grpc::Status st = reader->Finish();
    if (st.ok()) {
      EXPECT_FALSE(data.empty());
    }
    return st;
  });
  Matrix("Watch", doc, kReaders, [&](Role r) {
    v1::WatchRequest req;
    req.set_id(doc);
    auto ctx = Ctx(r);
    auto reader = Docs()->Watch(ctx.get(), req);
    v1::WatchEvent e;
    if (reader->Read(&e)) {
      EXPECT_TRUE(e.has_snapshot());
      EXPECT_EQ(e.snapshot().skeleton().nodes_size(), 6);
      ctx->TryCancel();
      while (reader->Read(&e)) {
      }
      reader->Finish();
      return grpc::Status::OK;
    }
    return reader->Finish();
  });
  Matrix("ImportDocument", "", kAnyone, [&](Role r) {
    v1::ImportDocumentResponse resp;
    auto ctx = Ctx(r);
    auto writer = Docs()->ImportDocument(ctx.get(), &resp);
    std::string swc = "1 0 0 0 0 1 -1\n2 0 1 0 0 1 1\n3 0 2 0 0 1 2\n";
    v1::ImportDocumentRequest msg;
    msg.mutable_header()->set_file_name("three.swc");
    msg.mutable_header()->set_size(swc.size());
    msg.set_chunk(swc);
    writer->Write(msg);
    writer->WritesDone();
    grpc::Status st = writer->Finish();
    if (st.ok()) {
      EXPECT_EQ(resp.document().owner(), UserOf(r));
    }
    return st;
  });
  // Last: deleting. Editors and viewers may not; then the owner does.
  std::string doomed = SharedDocument();
  std::string before = Fingerprint(doomed);
  for (Role r : {kNoToken, kBadToken, kEditor, kViewer, kStranger, kOwner}) {
    v1::DeleteDocumentRequest req;
    req.set_id(doomed);
    v1::DeleteDocumentResponse resp;
    grpc::Status st = Docs()->DeleteDocument(Ctx(r).get(), req, &resp);
    EXPECT_EQ(st.error_code(), kOwnerOnly.For(r)) << "DeleteDocument as " << RoleName(r);
    if (r != kOwner) {
      EXPECT_EQ(Fingerprint(doomed), before);
    }
  }
  v1::GetDocumentRequest get;
  get.set_id(doomed);
  v1::GetDocumentResponse got;
  EXPECT_EQ(Docs()->GetDocument(Ctx(kEditor).get(), get, &got).error_code(), NF);
}

TEST_F(AccessTest, EditServiceMatrix) {
  std::string doc = SharedDocument();
  Matrix("ApplyCommands", doc, kEditors, [&](Role r) {
    v1::ApplyCommandsResponse resp;
    return Edits()->ApplyCommands(Ctx(r).get(), MoveRequest(doc, false, r), &resp);
  });
  // A dry run changes nothing, so whoever may read may ask for one.
  Matrix("ApplyCommands validate_only", doc, kReaders, [&](Role r) {
    v1::ApplyCommandsResponse resp;
    grpc::Status st = Edits()->ApplyCommands(Ctx(r).get(), MoveRequest(doc, true, r), &resp);
    if (st.ok()) {
      EXPECT_FALSE(resp.committed());
    }
    return st;
  });
  Matrix("ApplyCommandsWithProgress", doc, kEditors, [&](Role r) {
    auto ctx = Ctx(r);
    auto reader = Edits()->ApplyCommandsWithProgress(ctx.get(), MoveRequest(doc, false, r));
    v1::ApplyCommandsEvent e;
    bool result = false;
    while (reader->Read(&e)) result = result || e.has_result();
    grpc::Status st = reader->Finish();
    if (st.ok()) {
      EXPECT_TRUE(result);
    }
    return st;
  });
  Matrix("Undo", doc, kEditors, [&](Role r) {
    v1::UndoRequest req;
    req.set_document(doc);
    v1::UndoResponse resp;
    return Edits()->Undo(Ctx(r).get(), req, &resp);
  });
  Matrix("Redo", doc, kEditors, [&](Role r) {
    v1::UndoRequest req;
    req.set_document(doc);
    v1::UndoResponse resp;
    return Edits()->Redo(Ctx(r).get(), req, &resp);
  });
  Matrix("CheckDocument", doc, kReaders, [&](Role r) {
    v1::CheckDocumentRequest req;
    req.set_document(doc);
    v1::CheckReport resp;
    return Edits()->CheckDocument(Ctx(r).get(), req, &resp);
  });
}

TEST_F(AccessTest, HistoryServiceMatrix) {
  std::string doc = SharedDocument();
  v1::ApplyCommandsResponse applied;
  ASSERT_TRUE(Edits()->ApplyCommands(Ctx(kOwner).get(), MoveRequest(doc), &applied).ok());
  Matrix("ListRevisions", doc, kReaders, [&](Role r) {
    v1::ListRevisionsRequest req;
    req.set_document(doc);
    req.set_include_deltas(true);
    v1::ListRevisionsResponse resp;
    grpc::Status st = History()->ListRevisions(Ctx(r).get(), req, &resp);
    if (st.ok()) {
      EXPECT_GE(resp.revisions_size(), 2);
    }
    return st;
  });
  Matrix("RestoreRevision", doc, kEditors, [&](Role r) {
    v1::RestoreRevisionRequest req;
    req.set_document(doc);
    req.set_revision(0);
    v1::RestoreRevisionResponse resp;
    return History()->RestoreRevision(Ctx(r).get(), req, &resp);
  });
}

TEST_F(AccessTest, CollaborationServiceMatrix) {
  std::string doc = SharedDocument();
  Matrix("SetSelection", doc, kReaders, [&](Role r) {
    v1::SetSelectionRequest req;
    req.set_document(doc);
    req.add_nodes(2);
    v1::Selection resp;
    return Collab()->SetSelection(Ctx(r).get(), req, &resp);
  });
  for (const char* method : {"GetSelection", "UndoSelection", "RedoSelection"}) {
    Matrix(method, doc, kReaders, [&](Role r) {
      v1::SelectionHistoryRequest req;
      req.set_document(doc);
      v1::Selection resp;
      std::string m = method;
      if (m == "GetSelection") return Collab()->GetSelection(Ctx(r).get(), req, &resp);
      if (m == "UndoSelection") return Collab()->UndoSelection(Ctx(r).get(), req, &resp);
      return Collab()->RedoSelection(Ctx(r).get(), req, &resp);
    });
  }
  Matrix("ListPresence", doc, kReaders, [&](Role r) {
    v1::ListPresenceRequest req;
    req.set_document(doc);
    v1::PresenceUpdate resp;
    return Collab()->ListPresence(Ctx(r).get(), req, &resp);
  });
  std::map<Role, std::string> comment_of;
  Matrix("AddComment", doc, kReaders, [&](Role r) {
    v1::AddCommentRequest req;
    req.set_document(doc);
    req.set_text(std::string("a note from the ") + RoleName(r));
    req.set_node(3);
    v1::Comment c;
    grpc::Status st = Collab()->AddComment(Ctx(r).get(), req, &c);
    if (st.ok()) comment_of[r] = c.id();
    return st;
  });
  // Each reader edits their own comment; the stranger tries the owner's.
  auto own = [&](Role r) { return comment_of.count(r) ? comment_of[r] : comment_of[kOwner]; };
  Matrix("EditComment", doc, kReaders, [&](Role r) {
    v1::EditCommentRequest req;
    req.set_document(doc);
    req.set_comment(own(r));
    req.set_text("edited");
    v1::Comment c;
    return Collab()->EditComment(Ctx(r).get(), req, &c);
  });
  Matrix("ResolveComment", doc, kReaders, [&](Role r) {
    v1::ResolveCommentRequest req;
    req.set_document(doc);
    req.set_comment(own(r));
    req.set_resolved(true);
    v1::Comment c;
    return Collab()->ResolveComment(Ctx(r).get(), req, &c);
  });
  Matrix("ListComments", doc, kReaders, [&](Role r) {
    v1::ListCommentsRequest req;
    req.set_document(doc);
    req.set_include_resolved(true);
    v1::ListCommentsResponse resp;
    grpc::Status st = Collab()->ListComments(Ctx(r).get(), req, &resp);
    if (st.ok()) {
      EXPECT_EQ(resp.comments_size(), 3);
    }
    return st;
  });
  Matrix("DeleteComment", doc, kReaders, [&](Role r) {
    v1::DeleteCommentRequest req;
    req.set_document(doc);
    req.set_comment(own(r));
    v1::DeleteCommentResponse resp;
    return Collab()->DeleteComment(Ctx(r).get(), req, &resp);
  });
}

TEST_F(AccessTest, MeshServiceMatrix) {
  std::string doc = SharedDocument();
  std::string off = TubeOff();
  Matrix("UploadMesh", "", kAnyone, [&](Role r) {
    // Each user uploads different bytes, so each mesh has one uploader.
    return Upload(r, off + "# " + RoleName(r) + "\n");
  });
  v1::Mesh mesh;
  ASSERT_TRUE(Upload(kOwner, off, &mesh).ok());
  ASSERT_EQ(mesh.id().size(), 64u) << "a SHA-256 content id";
  Matrix("GetMesh by id", "", kUploader, [&](Role r) {
    v1::GetMeshRequest req;
    req.set_mesh(mesh.id());
    v1::Mesh m;
    return Meshes()->GetMesh(Ctx(r).get(), req, &m);
  });
  // Attaching: the editor did not upload it, so for them it does not exist.
  Matrix("AttachMesh", doc, {OK, NF, PD, NF}, [&](Role r) {
    v1::AttachMeshRequest req;
    req.set_document(doc);
    req.set_mesh(mesh.id());
    v1::Mesh m;
    return Meshes()->AttachMesh(Ctx(r).get(), req, &m);
  });
  // Through the document, the mesh follows the document's access.
  Matrix("GetMesh by document", doc, kReaders, [&](Role r) {
    v1::GetMeshRequest req;
    req.set_document(doc);
    v1::Mesh m;
    grpc::Status st = Meshes()->GetMesh(Ctx(r).get(), req, &m);
    if (st.ok()) {
      EXPECT_EQ(m.id(), mesh.id());
    }
    return st;
  });
  for (bool by_document : {true, false}) {
    Matrix(by_document ? "DownloadMesh by document" : "DownloadMesh by id", doc,
           by_document ? kReaders : kUploader, [&](Role r) {
             v1::GetMeshRequest req;
             if (by_document) {
               req.set_document(doc);
             } else {
               req.set_mesh(mesh.id());
             }
             auto ctx = Ctx(r);
             auto reader = Meshes()->DownloadMesh(ctx.get(), req);
             v1::MeshChunk chunk;
             std::size_t faces = 0;
             while (reader->Read(&chunk)) faces += chunk.faces_size() / 3;
             grpc::Status st = reader->Finish();
             if (st.ok()) {
               EXPECT_EQ(faces, mesh.faces());
             }
             return st;
           });
  }
  // The same bytes uploaded by the editor make them an uploader too.
  v1::Mesh again;
  ASSERT_TRUE(Upload(kEditor, off, &again).ok());
  EXPECT_EQ(again.id(), mesh.id());
  v1::GetMeshRequest req;
  req.set_mesh(mesh.id());
  v1::Mesh m;
  EXPECT_TRUE(Meshes()->GetMesh(Ctx(kEditor).get(), req, &m).ok());
  EXPECT_EQ(Meshes()->GetMesh(Ctx(kViewer).get(), req, &m).error_code(), NF);
  // An unknown mesh and a hidden one read the same.
  v1::GetMeshRequest unknown;
  unknown.set_mesh(std::string(64, '0'));
  grpc::Status a = Meshes()->GetMesh(Ctx(kViewer).get(), unknown, &m);
  grpc::Status b = Meshes()->GetMesh(Ctx(kViewer).get(), req, &m);
  EXPECT_EQ(a.error_code(), NF);
  EXPECT_EQ(DetailOf(a).reason(), DetailOf(b).reason());
}

TEST_F(AccessTest, ExtractSkeletonNeedsTheMeshsUploader) {
  v1::Mesh mesh;
  // Bytes of the owner's only (MeshServiceMatrix made the editor an uploader of TubeOff()).
  ASSERT_TRUE(Upload(kOwner, TubeOff() + "# for extraction\n", &mesh).ok());
  Matrix("ExtractSkeleton", "", kUploader, [&](Role r) {
    v1::ExtractSkeletonRequest req;
    req.set_mesh(mesh.id());
    auto ctx = Ctx(r);
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    auto reader = Edits()->ExtractSkeleton(ctx.get(), req);
    v1::ExtractSkeletonEvent e;
    std::string created;
    while (reader->Read(&e))
      if (e.has_result()) created = e.result().document().owner();
    grpc::Status st = reader->Finish();
    if (st.ok()) {
      EXPECT_EQ(created, UserOf(r));
    }
    return st;
  });
}

TEST_F(AccessTest, SharingValidatesRolesAndUsers) {
  std::string doc = SharedDocument();
  v1::ShareDocumentResponse resp;
  ASSERT_TRUE(Share(doc, UserOf(kStranger), "viewer", kOwner, &resp).ok());
  ASSERT_EQ(resp.shares_size(), 3);
  std::map<std::string, std::string> shares;
  for (const auto& s : resp.shares()) shares[s.user()] = s.role();
  EXPECT_EQ(shares, (std::map<std::string, std::string>{
                        {"eddie", "editor"}, {"sam", "viewer"}, {"vera", "viewer"}}));
  ASSERT_TRUE(Share(doc, UserOf(kStranger), "", kOwner, &resp).ok());
  EXPECT_EQ(resp.shares_size(), 2);
  grpc::Status st = Share(doc, UserOf(kEditor), "owner");
  EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(DetailOf(st).reason(), "BAD_ROLE");
  st = Share(doc, UserOf(kOwner), "viewer");
  EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
  st = Share(doc, "bad name", "viewer");
  EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(DetailOf(st).reason(), "BAD_USER_NAME");
  st = Share(doc, "nobody", "viewer");
  EXPECT_EQ(st.error_code(), StatusCode::NOT_FOUND);
  EXPECT_EQ(DetailOf(st).reason(), "UNKNOWN_USER");
  // Upgrading a viewer to editor lets them edit.
  v1::ApplyCommandsResponse applied;
  EXPECT_EQ(Edits()->ApplyCommands(Ctx(kViewer).get(), MoveRequest(doc), &applied).error_code(),
            PD);
  ASSERT_TRUE(Share(doc, UserOf(kViewer), "editor").ok());
  EXPECT_TRUE(Edits()->ApplyCommands(Ctx(kViewer).get(), MoveRequest(doc), &applied).ok());
  // A refused stranger learns nothing: the same answer as for no document.
  v1::ShareDocumentRequest missing;
  missing.set_id("nosuchdoc");
  missing.set_user(UserOf(kStranger));
  missing.set_role("editor");
  grpc::Status hidden = Share(doc, UserOf(kStranger), "editor", kStranger);
  grpc::Status absent = Docs()->ShareDocument(Ctx(kStranger).get(), missing, &resp);
  EXPECT_EQ(hidden.error_code(), NF);
  EXPECT_EQ(absent.error_code(), NF);
  EXPECT_EQ(DetailOf(hidden).reason(), DetailOf(absent).reason());
}

// A watcher's stream: reads events on a thread until the stream ends.
TEST_F(AccessTest, RevokingEndsTheWatchAndDropsThePresence) {
  std::string doc = SharedDocument();
  auto stub = Docs();
  Feed viewer, owner;
  viewer.Start(stub.get(), Ctx(kViewer), doc);
  owner.Start(stub.get(), Ctx(kOwner), doc);
  auto presence = [&] {
    v1::ListPresenceRequest req;
    req.set_document(doc);
    v1::PresenceUpdate p;
    EXPECT_TRUE(Collab()->ListPresence(Ctx(kOwner).get(), req, &p).ok());
    return PresentUsers(p);
  };
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (presence() != std::set<std::string>{"olivia", "vera"} &&
         std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(presence(), (std::set<std::string>{"olivia", "vera"}));

  ASSERT_TRUE(Share(doc, UserOf(kViewer), "").ok());
  ASSERT_TRUE(viewer.WaitDone(std::chrono::seconds(10))) << "the revoked watch did not end";
  EXPECT_EQ(viewer.status.error_code(), NF);
  EXPECT_EQ(presence(), std::set<std::string>{"olivia"});
  // The owner's feed goes on and its last presence event no longer names her.
  v1::ApplyCommandsResponse applied;
  ASSERT_TRUE(Edits()->ApplyCommands(Ctx(kOwner).get(), MoveRequest(doc), &applied).ok());
  until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  bool saw_change = false;
  while (!saw_change && std::chrono::steady_clock::now() < until) {
    {
      std::lock_guard lock(owner.mu);
      for (const auto& e : owner.events)
        if (e.has_change() && e.change().revision() == applied.revision()) saw_change = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(saw_change);
  {
    std::lock_guard lock(owner.mu);
    const v1::PresenceUpdate* last = nullptr;
    for (const auto& e : owner.events)
      if (e.has_presence()) last = &e.presence();
    ASSERT_NE(last, nullptr);
    EXPECT_EQ(PresentUsers(*last), std::set<std::string>{"olivia"});
  }
  // Everything else says the document does not exist, for her.
  v1::GetDocumentRequest get;
  get.set_id(doc);
  v1::GetDocumentResponse got;
  EXPECT_EQ(Docs()->GetDocument(Ctx(kViewer).get(), get, &got).error_code(), NF);
  Feed again;
  again.Start(stub.get(), Ctx(kViewer), doc);
  ASSERT_TRUE(again.WaitDone(std::chrono::seconds(10)));
  EXPECT_EQ(again.status.error_code(), NF);
  EXPECT_TRUE(again.events.empty());
  v1::ListDocumentsRequest list;
  v1::ListDocumentsResponse listed;
  ASSERT_TRUE(Docs()->ListDocuments(Ctx(kViewer).get(), list, &listed).ok());
  for (const auto& d : listed.documents()) EXPECT_NE(d.id(), doc);
  // A stranger cannot learn who is there.
  v1::ListPresenceRequest req;
  req.set_document(doc);
  v1::PresenceUpdate p;
  EXPECT_EQ(Collab()->ListPresence(Ctx(kStranger).get(), req, &p).error_code(), NF);
}

TEST_F(AccessTest, DeletingEndsEveryWatch) {
  std::string doc = SharedDocument();
  auto stub = Docs();
  Feed editor;
  editor.Start(stub.get(), Ctx(kEditor), doc);
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    {
      std::lock_guard lock(editor.mu);
      if (!editor.events.empty()) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now(), until);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  v1::DeleteDocumentRequest del;
  del.set_id(doc);
  v1::DeleteDocumentResponse resp;
  ASSERT_TRUE(Docs()->DeleteDocument(Ctx(kOwner).get(), del, &resp).ok());
  ASSERT_TRUE(editor.WaitDone(std::chrono::seconds(10)));
  EXPECT_EQ(editor.status.error_code(), NF);
}

TEST_F(AccessTest, UserNameMetadataIsIgnored) {
  std::string doc = SharedDocument();
  // The stranger's token claiming to be the owner is still the stranger.
  v1::GetDocumentRequest get;
  get.set_id(doc);
  v1::GetDocumentResponse got;
  EXPECT_EQ(
      Docs()->GetDocument(WithToken(tokens_[kStranger], "olivia").get(), get, &got).error_code(),
      NF);
  // The owner's token with another name is still the owner.
  v1::CreateDocumentRequest create;
  v1::Document d;
  ASSERT_TRUE(Docs()->CreateDocument(WithToken(tokens_[kOwner], "sam").get(), create, &d).ok());
  EXPECT_EQ(d.owner(), "olivia");
  // No token but a name: refused.
  EXPECT_EQ(Docs()->GetDocument(WithToken("", "olivia").get(), get, &got).error_code(),
            StatusCode::UNAUTHENTICATED);
}

TEST_F(AccessTest, MalformedAuthorizationHeaders) {
  v1::ListDocumentsRequest req;
  v1::ListDocumentsResponse resp;
  for (const std::string& value :
       {std::string("Basic b2xpdmlhOnB3"), std::string("Bearer"), std::string("Bearer "),
        "Bearer " + tokens_[kOwner] + "x", "Bearer " + std::string(4000, 'a'), tokens_[kOwner],
        std::string("Bearer skl1.olivia."), std::string("Bearer skl1..x")}) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", value);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    grpc::Status st = Docs()->ListDocuments(&ctx, req, &resp);
    EXPECT_EQ(st.error_code(), StatusCode::UNAUTHENTICATED) << value.substr(0, 40);
  }
  // A header over the transport's metadata limit is refused before any handler
  // (on a connection of its own: the server may close it afterwards).
  {
    auto own = v1::DocumentService::NewStub(server_->NewChannel());
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + std::string(100000, 'a'));
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    EXPECT_EQ(own->ListDocuments(&ctx, req, &resp).error_code(), StatusCode::RESOURCE_EXHAUSTED);
  }
  // Two authorization values: refused even when one is valid.
  grpc::ClientContext twice;
  twice.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  twice.AddMetadata("authorization", "Bearer " + tokens_[kStranger]);
  twice.AddMetadata("authorization", "Bearer " + tokens_[kOwner]);
  grpc::Status twice_st = Docs()->ListDocuments(&twice, req, &resp);
  EXPECT_EQ(twice_st.error_code(), StatusCode::UNAUTHENTICATED) << twice_st.error_message();
  // The health service needs no token (container health checks).
  EXPECT_EQ(Health(server_->channel()), "SERVING");
}

TEST_F(AccessTest, UsersAddedAndRemovedWhileRunning) {
  std::string late = AddUserToken(auth_, "late");
  v1::CreateDocumentRequest create;
  v1::Document d;
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  grpc::Status st;
  do {
    st = Docs()->CreateDocument(WithToken(late).get(), create, &d);
    if (st.ok()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < until);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(d.owner(), "late");
  std::string out;
  ASSERT_EQ(RunCommand(std::string(SKELETONLAB_SERVER_BINARY) + " remove-user late --auth-file " +
                           auth_ + " 2>/dev/null",
                       &out),
            0);
  until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  do {
    st = Docs()->CreateDocument(WithToken(late).get(), create, &d);
    if (st.error_code() == StatusCode::UNAUTHENTICATED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < until);
  EXPECT_EQ(st.error_code(), StatusCode::UNAUTHENTICATED);
  // list-users shows who is left, and no hashes.
  ASSERT_EQ(
      RunCommand(std::string(SKELETONLAB_SERVER_BINARY) + " list-users --auth-file " + auth_, &out),
      0);
  EXPECT_EQ(out, "eddie\nolivia\nsam\nvera\n");
}

TEST_F(AccessTest, OneLogLinePerCallAndNeverAToken) {
  std::string doc = SharedDocument();
  v1::GetDocumentRequest get;
  get.set_id(doc);
  v1::GetDocumentResponse got;
  ASSERT_TRUE(Docs()->GetDocument(Ctx(kViewer).get(), get, &got).ok());
  ASSERT_EQ(Docs()->GetDocument(Ctx(kStranger).get(), get, &got).error_code(), NF);
  ASSERT_EQ(Docs()->GetDocument(Ctx(kBadToken).get(), get, &got).error_code(),
            StatusCode::UNAUTHENTICATED);
  std::string log;
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  std::regex viewer_line("msg=call method=GetDocument user=vera document=" + doc +
                         " code=OK latency_ms=[0-9]+\\.[0-9]{3}");
  std::regex stranger_line("msg=call method=GetDocument user=sam document=" + doc +
                           " code=NOT_FOUND latency_ms=");
  std::regex bad_line("msg=call method=GetDocument user=\"\" document=" + doc +
                      " code=UNAUTHENTICATED latency_ms=");
  do {
    log = server_->log();
    if (std::regex_search(log, viewer_line) && std::regex_search(log, stranger_line) &&
        std::regex_search(log, bad_line))
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (std::chrono::steady_clock::now() < until);
  EXPECT_TRUE(std::regex_search(log, viewer_line));
  EXPECT_TRUE(std::regex_search(log, stranger_line));
  EXPECT_TRUE(std::regex_search(log, bad_line));
  for (const auto& [role, token] : tokens_) {
    EXPECT_EQ(log.find(token), std::string::npos) << RoleName(role) << "'s token is in the log";
    std::string secret = token.substr(token.rfind('.') + 1);
    EXPECT_EQ(log.find(secret), std::string::npos) << RoleName(role) << "'s secret is in the log";
  }
  // Every call line has the five fields.
  std::size_t calls = 0;
  std::regex fields(
      " msg=call method=[A-Za-z]+ user=\\S+ document=\\S+ code=[A-Z_]+ latency_ms=\\S+$");
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" msg=call ") == std::string::npos) continue;
    ++calls;
    EXPECT_TRUE(std::regex_search(line, fields)) << line;
  }
  EXPECT_GT(calls, 3u);
}

}  // namespace
}  // namespace skeletonlab::testing
