// DocumentState: one live document in the server. It owns the core Document
// (skeleton, revision, every user's undo history and selection), the comments,
// the attached mesh's spatial index, the recent changes, and the watch hub; it
// runs the document's commands one at a time and makes each durable in the
// store before acknowledging it.
//
// Locking: command_mu_ serializes every mutation (the document's command
// sequence). state_mu_ guards the in-memory state: mutations take it
// exclusively only while they change memory; reads take it shared. The store
// write happens under command_mu_ only, so reads proceed while a commit is
// being made durable. Watchers never take either lock on the write path: the
// writer pushes events into their bounded queues (watch_hub.h).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "skeletonlab/doc/clipboard.h"
#include "skeletonlab/doc/document.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/mesh/triangle_mesh.h"
#include "skeletonlab/ops/copy.h"
#include "skeletonlab/status.h"
#include "skeletonlab/v1/collaboration.pb.h"
#include "skeletonlab/v1/documents.pb.h"
#include "skeletonlab/v1/editing.pb.h"
#include "skeletonlab/v1/history.pb.h"
#include "skeletonlab/v1/errors.pb.h"
#include "skeletonlab/v1/meshes.pb.h"
#include "store/store.h"
#include "watch_hub.h"

namespace skeletonlab::server {

namespace v1 = ::skeletonlab::v1;

// A mesh ready for operations: its description and its spatial index.
struct LiveMesh {
  std::string id;
  v1::Mesh info;
  std::shared_ptr<const SurfaceQuery> surface;  // built once per mesh
  std::shared_ptr<const TriangleMesh> mesh;     // the triangles (for download, extraction)
};

// What every document shares: the store, the clipboards, limits, and how to
// get a mesh's spatial index (cached across documents).
struct ServerShared {
  Store* store = nullptr;
  ClipboardStore<ops::Clipboard>* clipboards = nullptr;
  std::function<StatusOr<std::shared_ptr<const LiveMesh>>(const std::string& mesh_id)> load_mesh;
  std::size_t watch_queue = 1024;          // events per watcher before a resync
  std::size_t retained_changes = 10000;    // recent changes kept for resuming watchers
  std::size_t max_nodes = 5'000'000;       // per document
  std::size_t max_batch = 10'000;          // commands per batch
  std::uint64_t snapshot_bytes = 4 << 20;  // delta bytes between snapshots (at least)
};

// Cancellation and progress of a long call.
struct LongCall {
  std::function<bool()> cancelled;  // true once the client has gone
  std::function<void(const v1::Progress&)> progress;
};

class DocumentState : public std::enable_shared_from_this<DocumentState> {
 public:
  // Creates a new document (revision 0 holds `skeleton`) in the store.
  static StatusOr<std::shared_ptr<DocumentState>> Create(ServerShared* shared, std::string id,
                                                         std::string name, std::string owner,
                                                         Skeleton skeleton, std::string kind,
                                                         std::string mesh_id = {});
  // Loads a stored document: latest snapshot, the revisions after it, stacks,
  // selections and comments.
  static StatusOr<std::shared_ptr<DocumentState>> Load(ServerShared* shared,
                                                       const std::string& id);

  const std::string& id() const { return id_; }
  std::string owner() const;
  // The user's role: "owner", "editor", "viewer", or "" (none).
  std::string RoleOf(const std::string& user) const;
  std::uint64_t revision() const;
  v1::Document Describe(const std::string& user) const;

  // --- commands ---
  StatusOr<v1::ApplyCommandsResponse> ApplyCommands(const std::string& user,
                                                    const v1::ApplyCommandsRequest& request,
                                                    const LongCall* call = nullptr);
  // Undo (undo = true) or redo of the user's latest step.
  StatusOr<v1::UndoResponse> UndoRedo(const std::string& user, bool undo,
                                      std::optional<std::uint64_t> expected_revision,
                                      std::vector<v1::NodeConflict>* conflicts);
  StatusOr<v1::RestoreRevisionResponse> Restore(const std::string& user, std::uint64_t revision);
  Status Rename(const std::string& name);
  StatusOr<v1::Mesh> AttachMesh(const std::string& mesh_id);
  // Sets `user`'s role ("editor", "viewer"), or revokes it (""): a revoked
  // user's watchers are closed. REQUIRES: `role` is one of those and `user` is
  // not the owner (the service checks).
  Status Share(const std::string& user, const std::string& role);
  // Everyone the document is shared with: (user, role), by user.
  std::vector<std::pair<std::string, std::string>> Shares() const;
  // Ends every watch stream (the document was deleted).
  void CloseWatchers();
  // Writes the stored row's revision, update time and node count when commits
  // left them behind (at shutdown, and to repair a listing after a crash).
  Status FlushRow();

  // --- reads ---
  StatusOr<v1::GetDocumentResponse> Get(std::optional<std::uint64_t> revision, bool with_skeleton,
                                        const std::string& user) const;
  // The skeleton at a revision (current or past).
  StatusOr<Skeleton> SkeletonAt(std::optional<std::uint64_t> revision) const;
  StatusOr<v1::ListRevisionsResponse> ListRevisions(const v1::ListRevisionsRequest& r) const;
  StatusOr<v1::CheckReport> Check(std::uint64_t revision) const;
  std::shared_ptr<const LiveMesh> mesh() const;

  // --- selection and presence ---
  StatusOr<v1::Selection> SetSelection(const std::string& user, const v1::SetSelectionRequest& r);
  StatusOr<v1::Selection> SelectionHistory(const std::string& user, int direction);  // -1, 0, +1
  v1::PresenceUpdate Presence() const;

  // --- comments ---
  StatusOr<v1::Comment> AddComment(const std::string& user, const v1::AddCommentRequest& r);
  StatusOr<v1::Comment> EditComment(const std::string& user, const std::string& comment,
                                    std::optional<std::string> text, std::optional<bool> resolved);
  Status DeleteComment(const std::string& user, const std::string& comment);
  std::vector<v1::Comment> Comments(bool include_resolved) const;

  // --- watching ---
  // Registers a watcher and returns it with the first events: a snapshot, or
  // the changes after `from_revision` when still retained. Later events arrive
  // through the watcher's queue.
  std::shared_ptr<Watcher> Watch(const std::string& user, std::uint64_t from_revision,
                                 bool include_skeleton, std::function<void()> wake,
                                 std::vector<EventPtr>* first);
  void Unwatch(const std::shared_ptr<Watcher>& w);
  // A fresh snapshot event (for resyncs).
  EventPtr SnapshotEvent(v1::Snapshot::Reason reason, bool include_skeleton) const;
  std::size_t watchers() const { return hub_.size(); }
  // Publishes a heartbeat to every watcher.
  void Heartbeat();

 private:
  DocumentState(ServerShared* shared, std::string id);

  // The rows stored for one stack: a seq per row, oldest first. The first
  // `stale` rows are steps the document already dropped from a full stack;
  // they are deleted in bulk once there are kStaleRows of them.
  struct StackRows {
    std::deque<std::uint64_t> seqs;
    std::size_t stale = 0;
  };
  struct StackMirror {
    StackRows undo, redo;
  };
  static constexpr std::size_t kStaleRows = 64;
  struct StackBefore {
    std::size_t size = 0;
    std::uint64_t top = 0, second = 0;
  };
  static StackBefore Before(const std::deque<HistoryStep>& s);
  // The store changes that bring the stored stack in line with `after`.
  void SyncStack(const std::string& user, int stack, const StackBefore& before,
                 const std::deque<HistoryStep>& after, std::vector<StackChange>* out);

  // Makes a commit durable and publishes it. REQUIRES: command_mu_ held.
  Status Persist(const std::string& user, const Edit& edit, const std::string& op,
                 const std::string& kind, const StackBefore& undo_before,
                 const StackBefore& redo_before, const std::string& request_id,
                 const std::string& response);
  EventPtr ChangeEvent(std::uint64_t revision, const std::string& author, std::int64_t time_ms,
                       const std::string& op, const Edit& edit) const;
  void PublishPresence();
  void PublishComment(v1::CommentEvent::Kind kind, const v1::Comment& c, const std::string& user);
  v1::Selection SelectionOf(const std::string& user) const;  // REQUIRES: state_mu_ held
  std::string SnapshotBlob() const;  // REQUIRES: state_mu_ held
  void DescribeLocked(const std::string& user, v1::Document* out) const;

  ServerShared* const shared_;
  const std::string id_;

  std::mutex command_mu_;  // the command sequence
  mutable std::shared_mutex state_mu_;
  // Guarded by state_mu_:
  Document doc_;
  DocumentRow row_;
  bool row_dirty_ = false;  // the stored row lags row_ (guarded by state_mu_)
  std::map<std::string, std::string> shares_;  // user -> role
  std::map<std::string, v1::Comment> comments_;
  std::shared_ptr<const LiveMesh> mesh_;
  std::deque<EventPtr> recent_;  // the latest changes, oldest first
  // Guarded by command_mu_:
  std::map<std::string, StackMirror> mirrors_;
  std::uint64_t next_seq_ = 1;
  std::uint64_t bytes_since_snapshot_ = 0;
  std::uint64_t next_comment_ = 1;
  std::map<std::pair<std::string, std::string>, std::string> recent_requests_;
  std::deque<std::pair<std::string, std::string>> request_order_;

  WatchHub hub_;
};

std::int64_t NowMs();

}  // namespace skeletonlab::server
