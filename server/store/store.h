// The store: where the server keeps documents, their revisions, everyone's undo
// history, selections, comments, clipboards and meshes.
//
// An interface (docs/architecture.md, "Store"): SQLite is the embedded default;
// a networked store can stand behind the same calls. Blobs are serialized protobuf messages
// (server/store/records.proto) so every store keeps the same format.
//
// Thread-safety: implementations are safe to call from several threads; calls
// for one document are issued in order by the document's command sequence.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "skeletonlab/status.h"

namespace skeletonlab::server {

// The counts of a document's skeleton that a listing shows besides its nodes
// (v1::Document's links, components, loops, branches and kinds), kept in the
// document row so that listing a document that is not in memory needs no
// pass over its skeleton. Conversions: document_counts.h.
struct DocumentCounts {
  std::uint64_t links = 0;
  std::uint64_t components = 0;
  std::uint64_t loops = 0;
  std::uint64_t branches = 0;
  // Nodes by kind (see v1::KindCounts).
  std::uint64_t leaf = 0;
  std::uint64_t joint = 0;
  std::uint64_t branching = 0;
  std::uint64_t articulation = 0;
  std::uint64_t isolated = 0;
  bool operator==(const DocumentCounts&) const = default;
};

struct DocumentRow {
  std::string id;
  std::string name;
  std::string owner;
  std::int64_t create_time_ms = 0;
  std::int64_t update_time_ms = 0;
  std::uint64_t revision = 0;
  std::string mesh;  // attached mesh id, empty when none
  std::uint64_t nodes = 0;  // node count at `revision` (for listings)
  // The other counts at `revision` (for listings). nullopt when the store has
  // none for that revision: the row was written without them (a commit that
  // moved the revision, see CommitRecord::counts), or by a store of schema 1;
  // DocumentsBehindTheirRevisions then names the document.
  std::optional<DocumentCounts> counts;
};

struct RevisionRow {
  std::uint64_t revision = 0;
  std::string author;
  std::int64_t time_ms = 0;
  std::string op;    // "move", "remove+link", "undo", ...
  std::string kind;  // "edit", "undo", "redo", "restore", "import", "create"
  std::string summary;
  std::string delta;  // serialized skeletonlab.v1.Delta
  // undo, redo, restore: the revision undone, redone or restored.
  std::optional<std::uint64_t> of_revision;
};

// One change to a user's undo or redo stack. Stacks are ordered by seq.
// kDeleteThrough drops the oldest rows, up to and including `seq`, at once:
// the server trims a full stack's bottom in bulk rather than one row per edit
// (a loader keeps the newest steps only).
struct StackChange {
  enum class Kind { kPut, kDelete, kClear, kDeleteThrough };
  Kind kind = Kind::kPut;
  std::string user;
  int stack = 0;           // 0 undo, 1 redo
  std::uint64_t seq = 0;   // kPut, kDelete, kDeleteThrough
  std::string step;        // kPut: serialized StoredStep
};

// One change to an annotation (a comment, or one user's review marks) and the
// journal entry that records it. The store keeps each annotation's current
// state (for loading) and, in its journal, every state it had with the
// revision current at the time (for `log` and for reads of an old revision).
// Annotations make no revision of their own: several changes may carry the
// same revision, and the journal's order (seq) says which came first.
struct AnnotationRow {
  enum class Kind { kComment = 0, kReview = 1 };
  Kind kind = Kind::kComment;
  // The comment's id, or the user whose marks these are.
  std::string key = {};
  // What the annotation is after the change: a serialized v1::Comment, or the
  // user's StoredReviews (records.proto). Empty: it is gone (a deleted
  // comment, a user without marks).
  std::string state = {};
  std::uint64_t revision = 0;  // the document revision current at the change
  std::int64_t time_ms = 0;
  std::string user = {};  // who made the change
  // What `log` shows ("comment", "reply", "resolve", "review", ...). Empty for
  // a change that follows from an edit (a comment following its node, marks
  // going stale): journaled, not listed.
  std::string op = {};
  std::string summary = {};
  std::uint64_t nodes = 0;  // review changes: how many nodes' marks changed
  std::uint64_t seq = 0;    // given by the store; read back in lists
};

// Everything one committed revision writes, in one transaction.
struct CommitRecord {
  std::string document;
  RevisionRow revision;
  std::int64_t update_time_ms = 0;
  std::uint64_t nodes = 0;  // node count after the revision
  // With write_row: the other counts after the revision, when the server has
  // them. nullopt leaves the row's counts unknown (DocumentRow::counts) until
  // the next UpdateDocumentRow that has them.
  std::optional<DocumentCounts> counts;
  std::vector<StackChange> stack_changes;
  // Selections changed by the commit (deleted nodes leave them): user -> blob.
  std::vector<std::pair<std::string, std::string>> selections;
  // Annotations the commit changes, journaled with it (review marks it makes
  // stale: each user's marks as they are after it).
  std::vector<AnnotationRow> annotations;
  // The idempotency record of the request, when it had a request id.
  std::string request_user, request_id, request_response;
  // The lease epoch of the writer's copy (see Store; 0: the one held now).
  std::uint64_t lease_epoch = 0;
  // A full snapshot (serialized StoredSnapshot), when due, of the document at
  // `snapshot_revision`: the server takes it of the state the commit starts
  // from (its memory changes only after the commit), so usually the revision
  // before this one.
  std::optional<std::string> snapshot;
  std::uint64_t snapshot_revision = 0;
  // Also write the document row's revision, update time and counts. Most
  // commits leave them (one page write less per edit): the revisions are the
  // truth, LoadDocument reads the latest one, and the server writes the row
  // with snapshots, at shutdown and after a crash (DocumentsBehindTheirRevisions).
  bool write_row = false;
};

struct StoredStack {
  std::string user;
  int stack = 0;
  std::vector<std::pair<std::uint64_t, std::string>> steps;  // (seq, blob) by seq
};

// A document as stored: the latest snapshot, the revisions after it, the stacks.
struct LoadedDocument {
  DocumentRow row;
  std::uint64_t snapshot_revision = 0;
  std::string snapshot;               // serialized skeletonlab.v1.Skeleton
  std::vector<RevisionRow> revisions;  // after the snapshot, in order
  std::vector<StoredStack> stacks;
  std::vector<std::pair<std::string, std::string>> selections;  // user -> blob
  std::vector<std::pair<std::string, std::string>> comments;    // id -> blob
  std::vector<std::pair<std::string, std::string>> shares;      // user -> role
  std::vector<std::pair<std::string, std::string>> reviews;     // user -> marks blob
};

struct MeshRow {
  std::string id;
  std::string name;
  std::string info;  // serialized skeletonlab.v1.Mesh
  std::string data;  // the file's bytes
};

// A document's lease, in a store that several server instances share
// (docs/instances.md): the one instance that may change the document.
struct Lease {
  std::string holder;   // the holding instance's id; empty: nobody
  std::string address;  // where the holder takes calls (its --advertise address)
  std::uint64_t epoch = 0;        // raised each time the lease passes to another instance
  std::int64_t remaining_ms = 0;  // until it expires (by the store's clock)
  bool mine = false;              // held by this store's instance
};

// The writes of one document below take `epoch`: on a shared store, the epoch
// of the lease under which the writer loaded the document (0: whatever this
// instance holds now). A write under an older epoch than the one this
// instance holds is refused like one without the lease (LEASE_LOST): a copy
// loaded before the lease passed to another instance and back never writes.
// Stores that are not shared ignore it.
class Store {
 public:
  virtual ~Store() = default;

  // Whether other server instances may use this store at the same time. Then
  // every document is leased: one instance at a time loads and changes it,
  // and the store refuses the writes of an instance that no longer holds the
  // lease (fencing). False for SQLite (one server per data directory), whose
  // lease calls below grant everything.
  virtual bool shared() const { return false; }
  // Takes the document's lease for this store's instance, or renews it when
  // the instance holds it already (same epoch). Taken from another instance
  // only when theirs expired, or when it names this instance's own address
  // (an earlier process at this address, gone since: this one listens there
  // now); the epoch then rises, and every later write of the document by the
  // earlier holder fails. Otherwise returns the holder's lease (mine false).
  // NOT_FOUND when no such document exists.
  virtual StatusOr<Lease> AcquireLease(const std::string& doc) {
    Lease l;
    l.mine = true;
    l.remaining_ms = INT64_MAX;
    (void)doc;
    return l;
  }
  // Renews every lease this instance holds; returns the documents it held but
  // lost (another instance took them after they expired): from now on the
  // store refuses this instance's writes to them.
  virtual StatusOr<std::vector<std::string>> RenewLeases() {
    return std::vector<std::string>{};
  }
  // Gives the lease up (at shutdown), so that another instance takes the
  // document at once, without waiting for the expiry.
  virtual Status ReleaseLease(const std::string& doc) {
    (void)doc;
    return Status::Ok();
  }
  // Whether this instance holds the document's lease as far as the store
  // knows (it took it, and no write or renewal found it lost since). A write
  // of a document whose lease was lost fails with UNAVAILABLE (LEASE_LOST)
  // and changes nothing.
  virtual bool Holds(const std::string& doc) {
    (void)doc;
    return true;
  }
  // The address other instances forward this instance's calls to (known
  // once the server listens).
  virtual void SetAdvertisedAddress(const std::string& address) { (void)address; }
  // How long a lease lasts without renewal.
  virtual std::int64_t lease_ms() const { return INT64_MAX; }

  virtual Status CreateDocument(const DocumentRow& row, const RevisionRow& first,
                                const std::string& snapshot) = 0;
  virtual StatusOr<std::vector<DocumentRow>> ListDocuments() = 0;
  // NOT_FOUND when absent.
  virtual StatusOr<LoadedDocument> LoadDocument(const std::string& id) = 0;
  virtual Status RenameDocument(const std::string& id, const std::string& name,
                                std::int64_t time_ms, std::uint64_t epoch = 0) = 0;
  virtual Status SetDocumentMesh(const std::string& id, const std::string& mesh,
                                 std::uint64_t epoch = 0) = 0;
  virtual Status DeleteDocument(const std::string& id, std::uint64_t epoch = 0) = 0;

  // Appends a revision and everything that goes with it atomically; returns
  // after the transaction committed (durably, as the store's sync mode says).
  virtual Status Commit(const CommitRecord& record) = 0;
  // Writes a document row's revision, update time and counts at `revision`
  // (`counts` nullopt: not known, see DocumentRow::counts).
  virtual Status UpdateDocumentRow(const std::string& id, std::uint64_t revision,
                                   std::int64_t update_time_ms, std::uint64_t nodes,
                                   const std::optional<DocumentCounts>& counts,
                                   std::uint64_t epoch = 0) = 0;
  // The documents whose listing needs repairing: their row lags their latest
  // stored revision (the server stopped without writing it), or has no counts
  // for its revision (DocumentRow::counts).
  virtual StatusOr<std::vector<std::string>> DocumentsBehindTheirRevisions() = 0;
  // Revisions in [from, to], oldest first.
  virtual StatusOr<std::vector<RevisionRow>> Revisions(const std::string& doc,
                                                       std::uint64_t from,
                                                       std::uint64_t to) = 0;
  // The latest snapshot at or before `revision`: (its revision, blob).
  virtual StatusOr<std::pair<std::uint64_t, std::string>> SnapshotAtOrBefore(
      const std::string& doc, std::uint64_t revision) = 0;
  // One stored undo (stack 0) or redo (1) step, by its seq: NOT_FOUND when absent.
  virtual StatusOr<std::string> LoadStep(const std::string& doc, const std::string& user,
                                         int stack, std::uint64_t seq) = 0;
  // The stored response of an earlier request, if any.
  virtual StatusOr<std::optional<std::string>> FindRequest(const std::string& doc,
                                                           const std::string& user,
                                                           const std::string& request_id) = 0;

  virtual Status PutSelection(const std::string& doc, const std::string& user,
                              const std::string& blob, std::uint64_t epoch = 0) = 0;
  // Writes annotations' new states and journals the changes, in one
  // transaction, in the order given.
  virtual Status PutAnnotations(const std::string& doc,
                                const std::vector<AnnotationRow>& rows,
                                std::uint64_t epoch = 0) = 0;
  // The journal's listed changes (op not empty) at or before the position
  // (revision, seq) — all of `revision`'s when seq is 0 — newest first, at
  // most `limit`. Their state is not read.
  virtual StatusOr<std::vector<AnnotationRow>> ListedAnnotations(const std::string& doc,
                                                                 std::uint64_t revision,
                                                                 std::uint64_t seq,
                                                                 std::size_t limit) = 0;
  // Every annotation of `kind` as it was while `revision` was current: per
  // key, the last change made at or before it, when that left something;
  // ordered by key.
  virtual StatusOr<std::vector<AnnotationRow>> AnnotationsAt(const std::string& doc,
                                                             AnnotationRow::Kind kind,
                                                             std::uint64_t revision) = 0;
  virtual Status PutShare(const std::string& doc, const std::string& user,
                          const std::string& role,
                          std::uint64_t epoch = 0) = 0;  // empty role revokes
  // The documents shared with `user`: (document id, role), by id.
  virtual StatusOr<std::vector<std::pair<std::string, std::string>>> SharesOf(
      const std::string& user) = 0;

  virtual Status PutClipboard(const std::string& user, const std::string& blob) = 0;
  virtual StatusOr<std::optional<std::string>> GetClipboard(const std::string& user) = 0;

  // Content-addressed: putting an existing id is a no-op.
  virtual Status PutMesh(const MeshRow& mesh) = 0;
  // NOT_FOUND when absent. `with_data` false skips the file bytes.
  virtual StatusOr<MeshRow> GetMesh(const std::string& id, bool with_data) = 0;
  // Who may use a mesh by its id: the users who uploaded it (a mesh is
  // content-addressed, so several users may have uploaded the same bytes).
  virtual Status AddMeshUser(const std::string& mesh, const std::string& user) = 0;
  virtual StatusOr<bool> IsMeshUser(const std::string& mesh, const std::string& user) = 0;
};

enum class SyncMode { kNormal, kFull };

// Opens (creating when absent) the SQLite store under `data_dir` in WAL mode.
// Takes an exclusive lock on the directory: FAILED_PRECONDITION when another
// server holds it. A corrupt store, or one written by a newer version, is
// refused (DATA_LOSS / FAILED_PRECONDITION), never reset.
StatusOr<std::unique_ptr<Store>> OpenSqliteStore(const std::string& data_dir, SyncMode sync);

// Opens the PostgreSQL store at `uri`, a libpq connection URI
// ("postgresql:///skeletonlab?host=/run/postgresql&user=postgres"; Unix-socket
// hosts included), creating its schema in an empty database and upgrading an
// older one in place; one written by a newer version is refused
// (FAILED_PRECONDITION), never altered. Several servers may share one
// database: documents are leased (Store::AcquireLease) and every write of a
// document is fenced by its lease's epoch, in the write's transaction. Every
// Commit is one transaction, acknowledged after PostgreSQL committed it
// (synchronous_commit as the server is configured; on by default). Meshes are
// stored in the database, content-addressed as in SQLite. UNAVAILABLE when
// the database cannot be reached.
struct PostgresOptions {
  // This server instance: its id (empty: a random one, new at every start)
  // and the address other instances forward its documents' calls to.
  std::string instance;
  std::string address;
  // How long a lease lasts without renewal (the holder renews it several
  // times within this).
  std::int64_t lease_ms = 5000;
};
StatusOr<std::unique_ptr<Store>> OpenPostgresStore(const std::string& uri,
                                                   const PostgresOptions& options = {});

// True for a URI OpenPostgresStore takes ("postgresql://" or "postgres://").
bool IsPostgresUri(const std::string& uri);

// The URI without its password (in user:password@ or password=...), for logs.
std::string StoreUriForLog(const std::string& uri);

}  // namespace skeletonlab::server
