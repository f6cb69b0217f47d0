// DocumentState: one live document in the server. It owns the core Document
// (skeleton, revision, every user's undo history and selection), the comments,
// the attached mesh's spatial index, the recent changes, and the watch hub; it
// runs the document's commands one at a time and makes each durable in the
// store before acknowledging it.
//
// Locking: command_mu_ serializes every mutation (the document's command
// sequence; the services queue mutations on sequence() so that waiting for it
// costs no thread). state_mu_ guards the in-memory state: reads take it
// shared; a mutation computes its effect under command_mu_ alone (it is the
// only writer, so it may read the state without state_mu_), makes it durable
// in the store, and only then takes state_mu_ exclusively to apply it, for
// O(size of the edit). So readers never wait for an operation to compute nor
// for the store, and they see only committed states: a refused or failed store
// write leaves memory, the change feed and every undo stack as they were.
// Watchers never take either lock on the write path: the writer pushes events
// into their bounded queues (watch_hub.h).
//
// Parts: document_state.cc (loading, commits, reads), document_watch.cc
// (selections, presence, watching); the comments (document_comments.h), the
// stored undo stacks (undo_stack_mirror.h) and the stored records
// (store/record_codec.h) are their own.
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

#include "document_comments.h"
#include "document_reviews.h"
#include "live_mesh.h"
#include "skeletonlab/doc/clipboard.h"
#include "skeletonlab/doc/document.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/ops/copy.h"
#include "skeletonlab/status.h"
#include "skeletonlab/v1/collaboration.pb.h"
#include "skeletonlab/v1/documents.pb.h"
#include "skeletonlab/v1/editing.pb.h"
#include "skeletonlab/v1/history.pb.h"
#include "skeletonlab/v1/errors.pb.h"
#include "skeletonlab/v1/meshes.pb.h"
#include "store/store.h"
#include "undo_stack_mirror.h"
#include "watch_hub.h"
#include "work_pool.h"

namespace skeletonlab::server {

namespace v1 = ::skeletonlab::v1;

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
  // Bytes of recent changes kept per document for resuming watchers (on top
  // of the count limit above): a resuming watcher past them gets a snapshot.
  std::uint64_t retained_change_bytes = 64u << 20;
  // Bytes of undo and redo steps held in memory per document; older steps'
  // edits are read back from the store when they are undone or redone.
  std::size_t max_history_bytes = 64u << 20;
  // The same for the whole server: each loaded document gets an equal share
  // (at most max_history_bytes), kept in *history_share by the registry.
  std::size_t max_server_history_bytes = std::size_t{1} << 30;
  std::shared_ptr<std::atomic<std::size_t>> history_share =
      std::make_shared<std::atomic<std::size_t>>(64u << 20);
  // Where document sequences run (work_pool.h).
  WorkPool* pool = nullptr;
};

// How a call's work is stopped, and its progress reported.
struct LongCall {
  // OK to go on; otherwise why the call must stop: CANCELLED (the client went
  // away), DEADLINE_EXCEEDED, UNAVAILABLE (the server is shutting down),
  // RESOURCE_EXHAUSTED (its CPU budget is spent). Checked while the commands
  // compute (core/interrupt.h: within every 100 ms of work) and once more just
  // before the store transaction, so a call told it failed committed nothing.
  std::function<Status()> check;
  std::function<void(const v1::Progress&)> progress;  // may be empty
};

// After a large operation or import the allocator keeps the freed pages (a
// 1 000 000-node smooth frees hundreds of megabytes, an import its file and
// the parser's tables): give them back to the system, on `pool` (or here when
// null), a moment later and at most once a second, so that the server's
// resident memory returns near its working set.
void ReleaseMemorySoon(WorkPool* pool);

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
                                      std::vector<v1::NodeConflict>* conflicts,
                                      const LongCall* call = nullptr);
  StatusOr<v1::RestoreRevisionResponse> Restore(const std::string& user, std::uint64_t revision,
                                                const LongCall* call = nullptr);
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
  // The document's lease passed to another server instance (a shared store):
  // this copy is out of date from now on. Its watch streams end with
  // UNAVAILABLE (LEASE_LOST), so that they resume through the new holder.
  void HandOver();
  bool handed_over() const { return handed_over_.load(); }
  // The lease epoch this copy was loaded or created under (shared stores;
  // 0 otherwise): every store write of it carries it, so that a copy older
  // than the instance's current lease never writes (Store).
  void set_lease_epoch(std::uint64_t epoch) { lease_epoch_ = epoch; }
  std::uint64_t lease_epoch() const { return lease_epoch_; }
  // Writes the stored row's revision, update time and node count when commits
  // left them behind (at shutdown, and to repair a listing after a crash).
  Status FlushRow();
  // FlushRow when the last commit is at least `idle_ms` old and no command
  // runs (never waits for one).
  Status FlushRowIfIdle(std::int64_t idle_ms);

  // --- reads ---
  StatusOr<v1::GetDocumentResponse> Get(std::optional<std::uint64_t> revision, bool with_skeleton,
                                        const std::string& user) const;
  // The skeleton at a revision (current or past).
  StatusOr<Skeleton> SkeletonAt(std::optional<std::uint64_t> revision) const;
  StatusOr<v1::ListRevisionsResponse> ListRevisions(const v1::ListRevisionsRequest& r) const;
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
  // The comments as they were while `revision` was current (nullopt: now),
  // from the annotation journal. NOT_FOUND for a revision not reached.
  StatusOr<std::vector<v1::Comment>> CommentsAt(std::optional<std::uint64_t> revision,
                                                bool include_resolved) const;

  // --- review marks (document_reviews.h; document_review.cc) ---
  // Marks (clear false) or clears the caller's marks on the request's target,
  // stores them, publishes a ReviewEvent when any changed, and returns the
  // status after. INVALID_ARGUMENT unless exactly one target (NO_TARGET,
  // SEVERAL_TARGETS); NOT_FOUND for unknown nodes (marking) or branches.
  StatusOr<v1::ReviewStatus> Review(const std::string& user, const v1::ReviewRequest& r,
                                    bool clear);
  v1::ReviewStatus ReviewStatusNow() const;
  // The same, with each user's fresh marks when `include_marks`.
  v1::ReviewStatus ReviewStatusNow(bool include_marks) const;
  // The status as it was while `revision` was current (nullopt: now), against
  // that revision's skeleton; `include_marks` lists each user's fresh marks.
  // NOT_FOUND for a revision not reached.
  StatusOr<v1::ReviewStatus> ReviewStatusAt(std::optional<std::uint64_t> revision,
                                            bool include_marks) const;
  // Every review mark, by user then node, for a native JSON export: as they
  // were while `revision` was current (nullopt: now).
  StatusOr<std::vector<DocumentReview>> ReviewMarks(std::optional<std::uint64_t> revision) const;
  // The comments and review marks of an imported native JSON file, kept as
  // they were (authors, times, resolver, threads, anchors, staleness) on the
  // new document; what cannot be anchored is said in `report` (comments
  // orphaned, replies without their thread, marks of nodes that are not
  // there), never dropped silently. `user` authors comments without one.
  Status ImportAnnotations(const std::string& user, const DocumentExtras& extras,
                           ImportReport* report);
  v1::NextUnreviewedResponse NextUnreviewed(const std::string& user, bool team) const;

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
  // Sets the bytes of undo history this document keeps in memory (its share of
  // the server's budget); evicts at once to fit.
  void SetHistoryBudget(std::size_t bytes);

  // The lane the services queue this document's mutations on.
  Sequence& sequence() { return sequence_; }
  // Publishes a heartbeat to every watcher.
  void Heartbeat();

 private:
  DocumentState(ServerShared* shared, std::string id);
  DocumentOptions DocOptions() const {
    DocumentOptions o;
    o.max_history_bytes = shared_->history_share->load();
    return o;
  }

  // A commit's delta, converted from its edit once: the reply copies the
  // message, the change event takes it, and the stored revision and a pushed
  // undo or redo step hold its bytes.
  struct CommitDelta {
    explicit CommitDelta(const Edit& edit);
    v1::Delta message;
    std::string blob;  // the message, serialized
  };

  // nullopt for the current revision (or none given: read memory), the
  // revision for an older one (read the journal); NOT_FOUND
  // (UNKNOWN_REVISION) past the current one.
  StatusOr<std::optional<std::uint64_t>> PastRevision(std::optional<std::uint64_t> revision) const;
  // Every user's review marks as they were while `revision` was current.
  StatusOr<DocumentReviews> ReviewsAt(std::uint64_t revision) const;

  // Reads the top step of `user`'s undo (0) or redo (1) stack back from the
  // store when memory dropped its edit. REQUIRES: command_mu_ held.
  Status EnsureTopStepLoaded(const std::string& user, int stack);

  // Makes a prepared commit durable (after a last `stop` check, when given:
  // the call's interruption check), then applies it to memory and publishes
  // it. `delta` is CommitDelta(prepared.edit). REQUIRES: command_mu_ held, and
  // `prepared` prepared against doc_ as it is.
  // `of_revision`: for an undo, redo or restore, the revision it undid,
  // redid or restored (the revision log names it).
  Status Persist(PreparedCommit prepared, CommitDelta delta, const std::string& op,
                 const std::string& kind, const std::string& request_id,
                 const std::string& response, const std::function<Status()>& stop,
                 std::optional<std::uint64_t> of_revision = std::nullopt);
  // Keeps a request id's reply for retries (REQUIRES: state_mu_ held
  // exclusively); the oldest of more than 1000 are forgotten.
  void RememberRequestLocked(const std::string& user, const std::string& request_id,
                             const std::string& response);
  // Stores `user`'s new clipboard (it survives a restart), then keeps it in
  // memory.
  Status KeepClipboard(const std::string& user, const ops::Clipboard& clip);
  // The user's clipboard: in memory, or else the stored one; nullptr when none.
  std::shared_ptr<const ops::Clipboard> ClipboardOf(const std::string& user);
  void PublishPresence();
  void PublishComment(v1::CommentEvent::Kind kind, const v1::Comment& c, const std::string& user);
  v1::Selection SelectionOf(const std::string& user) const;  // REQUIRES: state_mu_ held
  std::string SnapshotBlob() const;  // REQUIRES: state_mu_ held
  void DescribeLocked(const std::string& user, v1::Document* out) const;
  // The skeleton's counts (nodes, links, components, branches, kinds) for a
  // listing, computed once per revision (they cost O(nodes)).
  // REQUIRES: state_mu_ held (shared is enough).
  const v1::Document& CountsLocked() const;

  ServerShared* const shared_;
  const std::string id_;

  std::mutex command_mu_;  // the command sequence
  std::atomic<bool> handed_over_{false};
  std::atomic<std::uint64_t> lease_epoch_{0};
  mutable std::shared_mutex state_mu_;
  // Guarded by state_mu_:
  Document doc_;
  DocumentRow row_;
  bool row_dirty_ = false;  // the stored row lags row_ (guarded by state_mu_)
  std::map<std::string, std::string> shares_;  // user -> role
  // (Changed under command_mu_ too.)
  DocumentComments comments_;
  DocumentReviews reviews_;
  std::shared_ptr<const LiveMesh> mesh_;
  std::deque<EventPtr> recent_;  // the latest changes, oldest first
  std::uint64_t recent_bytes_ = 0;  // their serialized size
  // CountsLocked's cache.
  mutable std::mutex counts_mu_;
  mutable std::uint64_t counts_revision_ = ~std::uint64_t{0};
  mutable v1::Document counts_;
  // Guarded by command_mu_:
  UndoStackMirror stacks_;  // the stored rows of every user's stacks
  std::uint64_t bytes_since_snapshot_ = 0;
  std::map<std::pair<std::string, std::string>, std::string> recent_requests_;
  std::deque<std::pair<std::string, std::string>> request_order_;

  WatchHub hub_;
  Sequence sequence_;
};

std::int64_t NowMs();

}  // namespace skeletonlab::server
