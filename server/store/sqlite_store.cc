// The embedded store on SQLite (WAL mode). One connection guarded by a mutex;
// prepared statements are cached.
//
// Commits go through group commit (store/group_commit.h) into the commit
// journal (store/commit_journal.h), and from there into SQLite in batches on
// the applier thread. Every other call first writes what is pending, so it
// sees every acknowledged commit.
#include <fcntl.h>
#include <malloc.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "log.h"
#include "store/commit_journal.h"
#include "store/group_commit.h"
#include "store/store.h"

namespace skeletonlab::server {
namespace {

// The schema's version, in meta.schema_version. A store of an older version is
// upgraded in place at open (kMigrations); one of a newer version is refused.
//   1  the first
//   2  documents: the listing's counts besides nodes, and counts_revision, the
//      revision they are of (NULL: never counted)
//   3  revisions: of_revision, the revision an undo, redo or restore undid,
//      redid or restored (NULL for the others, and for rows of version 2)
//   4  reviews: each user's review marks on a document
//   5  annotations: the journal of comments and review marks
constexpr int kSchemaVersion = 5;

// The schema of kSchemaVersion, for a new store. Every statement is also
// harmless on a store already at this version (IF NOT EXISTS).
const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS documents(
  id TEXT PRIMARY KEY, name TEXT NOT NULL, owner TEXT NOT NULL,
  create_time INTEGER NOT NULL, update_time INTEGER NOT NULL,
  revision INTEGER NOT NULL, mesh TEXT NOT NULL DEFAULT '', nodes INTEGER NOT NULL DEFAULT 0,
  links INTEGER NOT NULL DEFAULT 0, components INTEGER NOT NULL DEFAULT 0,
  loops INTEGER NOT NULL DEFAULT 0, branches INTEGER NOT NULL DEFAULT 0,
  leaf INTEGER NOT NULL DEFAULT 0, joint INTEGER NOT NULL DEFAULT 0,
  branching INTEGER NOT NULL DEFAULT 0, articulation INTEGER NOT NULL DEFAULT 0,
  isolated INTEGER NOT NULL DEFAULT 0, counts_revision INTEGER);
CREATE TABLE IF NOT EXISTS revisions(
  doc TEXT NOT NULL, revision INTEGER NOT NULL, author TEXT NOT NULL, time INTEGER NOT NULL,
  op TEXT NOT NULL, kind TEXT NOT NULL, summary TEXT NOT NULL, delta BLOB NOT NULL,
  of_revision INTEGER, PRIMARY KEY(doc, revision)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS snapshots(
  doc TEXT NOT NULL, revision INTEGER NOT NULL, skeleton BLOB NOT NULL,
  PRIMARY KEY(doc, revision)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS stacks(
  doc TEXT NOT NULL, user TEXT NOT NULL, stack INTEGER NOT NULL, seq INTEGER NOT NULL,
  step BLOB NOT NULL, PRIMARY KEY(doc, user, stack, seq)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS selections(
  doc TEXT NOT NULL, user TEXT NOT NULL, state BLOB NOT NULL,
  PRIMARY KEY(doc, user)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS comments(
  doc TEXT NOT NULL, id TEXT NOT NULL, data BLOB NOT NULL,
  PRIMARY KEY(doc, id)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS shares(
  doc TEXT NOT NULL, user TEXT NOT NULL, role TEXT NOT NULL,
  PRIMARY KEY(doc, user)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS requests(
  doc TEXT NOT NULL, user TEXT NOT NULL, request_id TEXT NOT NULL, revision INTEGER NOT NULL,
  response BLOB NOT NULL, PRIMARY KEY(doc, user, request_id)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS clipboards(user TEXT PRIMARY KEY, data BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS meshes(
  id TEXT PRIMARY KEY, name TEXT NOT NULL, info BLOB NOT NULL, data BLOB NOT NULL);
CREATE INDEX IF NOT EXISTS shares_by_user ON shares(user);
CREATE TABLE IF NOT EXISTS mesh_users(
  mesh TEXT NOT NULL, user TEXT NOT NULL, PRIMARY KEY(mesh, user)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS reviews(
  doc TEXT NOT NULL, user TEXT NOT NULL, marks BLOB NOT NULL,
  PRIMARY KEY(doc, user)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS annotations(
  seq INTEGER PRIMARY KEY AUTOINCREMENT, doc TEXT NOT NULL, revision INTEGER NOT NULL,
  time INTEGER NOT NULL, user TEXT NOT NULL, kind INTEGER NOT NULL, key TEXT NOT NULL,
  op TEXT NOT NULL, summary TEXT NOT NULL, nodes INTEGER NOT NULL, state BLOB NOT NULL);
CREATE INDEX IF NOT EXISTS annotations_by_revision ON annotations(doc, revision, seq);
)sql";

// The upgrade from version `to` - 1 to `to`, run in one transaction with the
// version's update. A step may assume exactly the previous version's schema.
struct Migration {
  int to;
  const char* sql;
};
const Migration kMigrations[] = {
    // Rows of version 1 have no counts: counts_revision NULL makes
    // DocumentsBehindTheirRevisions name them, and the server recounts them at
    // its next start (Registry::RepairListings).
    {2, R"sql(
ALTER TABLE documents ADD COLUMN links INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN components INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN loops INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN branches INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN leaf INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN joint INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN branching INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN articulation INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN isolated INTEGER NOT NULL DEFAULT 0;
ALTER TABLE documents ADD COLUMN counts_revision INTEGER;
)sql"},
    // Older undo, redo and restore rows do not say what they undid.
    {3, R"sql(
ALTER TABLE revisions ADD COLUMN of_revision INTEGER;
)sql"},
    // Review marks are new: nobody has any yet.
    {4, R"sql(
CREATE TABLE IF NOT EXISTS reviews(
  doc TEXT NOT NULL, user TEXT NOT NULL, marks BLOB NOT NULL,
  PRIMARY KEY(doc, user)) WITHOUT ROWID;
)sql"},
    // The journal is new: an upgraded store knows its annotations as they are
    // now, from the document's current revision on (reads of earlier
    // revisions show none), and lists none of them in `log`.
    {5, R"sql(
CREATE TABLE IF NOT EXISTS annotations(
  seq INTEGER PRIMARY KEY AUTOINCREMENT, doc TEXT NOT NULL, revision INTEGER NOT NULL,
  time INTEGER NOT NULL, user TEXT NOT NULL, kind INTEGER NOT NULL, key TEXT NOT NULL,
  op TEXT NOT NULL, summary TEXT NOT NULL, nodes INTEGER NOT NULL, state BLOB NOT NULL);
INSERT INTO annotations(doc, revision, time, user, kind, key, op, summary, nodes, state)
  SELECT c.doc, d.revision, d.update_time, '', 0, c.id, '', '', 0, c.data
  FROM comments c JOIN documents d ON d.id = c.doc ORDER BY c.doc, c.id;
INSERT INTO annotations(doc, revision, time, user, kind, key, op, summary, nodes, state)
  SELECT r.doc, d.revision, d.update_time, '', 1, r.user, '', '', 0, r.marks
  FROM reviews r JOIN documents d ON d.id = r.doc ORDER BY r.doc, r.user;
)sql"},
};

// The columns of a document row, in ReadDoc's order.
#define SKL_DOCUMENT_COLUMNS                                                              \
  "id,name,owner,create_time,update_time,revision,mesh,nodes,links,components,loops,"    \
  "branches,leaf,joint,branching,articulation,isolated,counts_revision"

// How many request ids are kept per document for idempotent retries.
constexpr int kRequestsKept = 1000;

class Stmt {
 public:
  Stmt() = default;
  Stmt(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) s_ = nullptr;
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() { return s_; }
  void Reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  void Bind(int i, const std::string& v) {
    sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  // The bytes must outlive the statement's next step (a large blob is not
  // copied).
  void BindStatic(int i, const std::string& v) {
    sqlite3_bind_blob64(s_, i, v.data(), v.size(), SQLITE_STATIC);
  }
  void BindText(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void Bind(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
  std::string Blob(int c) {
    const void* p = sqlite3_column_blob(s_, c);
    int n = sqlite3_column_bytes(s_, c);
    return p ? std::string(static_cast<const char*>(p), n) : std::string();
  }
  std::string Text(int c) {
    const unsigned char* p = sqlite3_column_text(s_, c);
    int n = sqlite3_column_bytes(s_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
  }
  std::int64_t Int(int c) { return sqlite3_column_int64(s_, c); }

 private:
  sqlite3_stmt* s_ = nullptr;
};

class SqliteStore final : public Store {
 public:
  SqliteStore(sqlite3* db, int lock_fd) : db_(db), lock_fd_(lock_fd) {}
  ~SqliteStore() override {
    CloseJournal();
    statements_.clear();
    sqlite3_close(db_);
    if (lock_fd_ >= 0) close(lock_fd_);
  }

  Status CreateDocument(const DocumentRow& row, const RevisionRow& first,
                        const std::string& snapshot) override {
    if (journaling_) return JournalCreate(row, first, snapshot);
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    SKL_RETURN_IF_ERROR(Done(S("BEGIN IMMEDIATE")));
    Status st = CreateLocked(row, first, snapshot);
    ForgetLatestRevision(row.id);
    return Finish(st);
  }

  // A new document is durable once journaled, like a commit: SQLite takes a
  // large import's megabytes of snapshot on the applier. Its id must be new
  // (the one constraint its rows could break), which is checked first.
  Status JournalCreate(const DocumentRow& row, const RevisionRow& first,
                       const std::string& snapshot) {
    auto exists = [&] {
      return Status::Internal("store: document " + row.id + " exists already");
    };
    {
      std::lock_guard lock(journal_mu_);
      if (latest_revision_.count(row.id)) return exists();
    }
    {
      std::lock_guard lock(mu_);
      SKL_RETURN_IF_ERROR(DrainLocked());
      Stmt& q = S("SELECT 1 FROM documents WHERE id=?");
      q.BindText(1, row.id);
      int rc = sqlite3_step(q.get());
      q.Reset();
      if (rc == SQLITE_ROW) return exists();
      if (rc != SQLITE_DONE) return Error("reading document " + row.id);
    }
    std::string bytes = EncodeCreateRecord(row, first, snapshot);
    bool wake = false;
    {
      std::lock_guard lock(journal_mu_);
      if (latest_revision_.count(row.id)) return exists();
      std::vector<std::uint64_t> seqs;
      SKL_RETURN_IF_ERROR(journal_->Append({bytes}, &seqs));
      latest_revision_[row.id] = first.revision;
      pending_bytes_ += bytes.size();
      pending_.push_back({seqs[0], std::move(bytes)});
      wake = applier_sleeping_ || pending_.size() >= kApplyBatch;
    }
    if (wake) journal_cv_.notify_one();
    return Status::Ok();
  }

  Status CreateLocked(const DocumentRow& row, const RevisionRow& first,
                      const std::string& snapshot) {
    {
      Stmt& d = S("INSERT INTO documents(" SKL_DOCUMENT_COLUMNS
                  ") VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
      d.BindText(1, row.id);
      d.BindText(2, row.name);
      d.BindText(3, row.owner);
      d.Bind(4, row.create_time_ms);
      d.Bind(5, row.update_time_ms);
      d.Bind(6, static_cast<std::int64_t>(row.revision));
      d.BindText(7, row.mesh);
      d.Bind(8, static_cast<std::int64_t>(row.nodes));
      BindCounts(d, 9, row.revision, row.counts);
      SKL_RETURN_IF_ERROR(Done(d));
    }
    SKL_RETURN_IF_ERROR(InsertRevision(row.id, first));
    return InsertSnapshot(row.id, row.revision, snapshot);
  }

  StatusOr<std::vector<DocumentRow>> ListDocuments() override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("SELECT " SKL_DOCUMENT_COLUMNS " FROM documents ORDER BY id");
    std::vector<DocumentRow> out;
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) out.push_back(ReadDoc(q));
    q.Reset();
    if (rc != SQLITE_DONE) return Error("listing documents");
    return out;
  }

  StatusOr<LoadedDocument> LoadDocument(const std::string& id) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    LoadedDocument out;
    {
      Stmt& q = S("SELECT " SKL_DOCUMENT_COLUMNS " FROM documents WHERE id=?");
      q.BindText(1, id);
      int rc = sqlite3_step(q.get());
      if (rc == SQLITE_ROW) out.row = ReadDoc(q);
      q.Reset();
      if (rc == SQLITE_DONE) return Status::NotFound("no document " + id);
      if (rc != SQLITE_ROW) return Error("reading document " + id);
    }
    {
      // The row's revision may lag (most commits leave it): the latest stored
      // revision is the document's.
      Stmt& q = S("SELECT revision, time FROM revisions WHERE doc=? ORDER BY revision DESC "
                  "LIMIT 1");
      q.BindText(1, id);
      int rc = sqlite3_step(q.get());
      if (rc == SQLITE_ROW && static_cast<std::uint64_t>(q.Int(0)) > out.row.revision) {
        out.row.revision = static_cast<std::uint64_t>(q.Int(0));
        out.row.update_time_ms = std::max(out.row.update_time_ms, q.Int(1));
        out.row.counts.reset();  // of an older revision
      }
      q.Reset();
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Error("reading revisions of " + id);
    }
    {
      Stmt& q = S("SELECT revision, skeleton FROM snapshots WHERE doc=? ORDER BY revision DESC "
                  "LIMIT 1");
      q.BindText(1, id);
      int rc = sqlite3_step(q.get());
      if (rc == SQLITE_ROW) {
        out.snapshot_revision = static_cast<std::uint64_t>(q.Int(0));
        out.snapshot = q.Blob(1);
      }
      q.Reset();
      if (rc != SQLITE_ROW) return Status(StatusCode::kDataLoss, "document " + id + " has no snapshot");
    }
    SKL_ASSIGN_OR_RETURN(out.revisions,
                         RevisionsLocked(id, out.snapshot_revision + 1, out.row.revision));
    {
      Stmt& q = S("SELECT user, stack, seq, step FROM stacks WHERE doc=? ORDER BY user, stack, seq");
      q.BindText(1, id);
      int rc;
      while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) {
        std::string user = q.Text(0);
        int stack = static_cast<int>(q.Int(1));
        if (out.stacks.empty() || out.stacks.back().user != user || out.stacks.back().stack != stack)
          out.stacks.push_back({user, stack, {}});
        out.stacks.back().steps.emplace_back(static_cast<std::uint64_t>(q.Int(2)), q.Blob(3));
      }
      q.Reset();
      if (rc != SQLITE_DONE) return Error("reading undo stacks");
    }
    SKL_RETURN_IF_ERROR(Pairs("SELECT user, state FROM selections WHERE doc=?", id, &out.selections));
    SKL_RETURN_IF_ERROR(Pairs("SELECT id, data FROM comments WHERE doc=? ORDER BY id", id,
                              &out.comments));
    SKL_RETURN_IF_ERROR(Pairs("SELECT user, role FROM shares WHERE doc=?", id, &out.shares));
    SKL_RETURN_IF_ERROR(Pairs("SELECT user, marks FROM reviews WHERE doc=? ORDER BY user", id,
                              &out.reviews));
    return out;
  }

  Status RenameDocument(const std::string& id, const std::string& name,
                        std::int64_t time_ms, std::uint64_t /*epoch: one server per directory*/) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("UPDATE documents SET name=?, update_time=? WHERE id=?");
    q.BindText(1, name);
    q.Bind(2, time_ms);
    q.BindText(3, id);
    return Done(q);
  }

  Status SetDocumentMesh(const std::string& id, const std::string& mesh,
                         std::uint64_t /*epoch: one server per directory*/) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("UPDATE documents SET mesh=? WHERE id=?");
    q.BindText(1, mesh);
    q.BindText(2, id);
    return Done(q);
  }

  Status DeleteDocument(const std::string& id, std::uint64_t /*epoch: one server per directory*/) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    SKL_RETURN_IF_ERROR(Done(S("BEGIN IMMEDIATE")));
    Status st = Status::Ok();
    for (const char* table : {"documents", "revisions", "snapshots", "stacks", "selections",
                              "comments", "shares", "requests", "reviews", "annotations"}) {
      std::string sql = std::string("DELETE FROM ") + table +
                        (std::string(table) == "documents" ? " WHERE id=?" : " WHERE doc=?");
      Stmt q(db_, sql.c_str());
      q.BindText(1, id);
      st = Done(q);
      if (!st.ok()) break;
    }
    st = Finish(st);
    if (st.ok()) ForgetLatestRevision(id);
    return st;
  }

  // Journaled commits (the default, --sync normal) are durable once their
  // record is in the journal: one write(2) for the group, and the applier
  // writes them into SQLite afterwards. A commit with a snapshot (megabytes,
  // rare) and every commit under --sync full (one fsync each, as SQLite's
  // FULL gives) go into SQLite directly, after the journal's backlog.
  Status Commit(const CommitRecord& r) override {
    return group_.Commit(r, [this](const std::vector<const CommitRecord*>& group,
                                   std::vector<Status>* out) { WriteGroup(group, out); });
  }

  Status UpdateDocumentRow(const std::string& id, std::uint64_t revision,
                           std::int64_t update_time_ms, std::uint64_t nodes,
                           const std::optional<DocumentCounts>& counts,
                           std::uint64_t /*epoch: one server per directory*/) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    return UpdateRowLocked(id, revision, update_time_ms, nodes, counts);
  }

  StatusOr<std::vector<std::string>> DocumentsBehindTheirRevisions() override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("SELECT d.id FROM documents d WHERE d.counts_revision IS NULL OR "
                "d.counts_revision <> d.revision OR d.revision < "
                "(SELECT MAX(r.revision) FROM revisions r WHERE r.doc = d.id) ORDER BY d.id");
    std::vector<std::string> out;
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) out.push_back(q.Text(0));
    q.Reset();
    if (rc != SQLITE_DONE) return Error("reading documents");
    return out;
  }

  StatusOr<std::vector<RevisionRow>> Revisions(const std::string& doc, std::uint64_t from,
                                               std::uint64_t to) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    return RevisionsLocked(doc, from, to);
  }

  StatusOr<std::pair<std::uint64_t, std::string>> SnapshotAtOrBefore(
      const std::string& doc, std::uint64_t revision) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("SELECT revision, skeleton FROM snapshots WHERE doc=? AND revision<=? "
                "ORDER BY revision DESC LIMIT 1");
    q.BindText(1, doc);
    q.Bind(2, static_cast<std::int64_t>(revision));
    int rc = sqlite3_step(q.get());
    std::pair<std::uint64_t, std::string> out;
    if (rc == SQLITE_ROW) out = {static_cast<std::uint64_t>(q.Int(0)), q.Blob(1)};
    q.Reset();
    if (rc == SQLITE_DONE) return Status::NotFound("no snapshot of " + doc);
    if (rc != SQLITE_ROW) return Error("reading snapshot");
    return out;
  }

  StatusOr<std::optional<std::string>> FindRequest(const std::string& doc,
                                                   const std::string& user,
                                                   const std::string& request_id) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("SELECT response FROM requests WHERE doc=? AND user=? AND request_id=?");
    q.BindText(1, doc);
    q.BindText(2, user);
    q.BindText(3, request_id);
    int rc = sqlite3_step(q.get());
    std::optional<std::string> out;
    if (rc == SQLITE_ROW) out = q.Blob(0);
    q.Reset();
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Error("reading request");
    return out;
  }

  StatusOr<std::string> LoadStep(const std::string& doc, const std::string& user, int stack,
                                 std::uint64_t seq) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("SELECT step FROM stacks WHERE doc=? AND user=? AND stack=? AND seq=?");
    q.BindText(1, doc);
    q.BindText(2, user);
    q.Bind(3, static_cast<std::int64_t>(stack));
    q.Bind(4, static_cast<std::int64_t>(seq));
    int rc = sqlite3_step(q.get());
    std::string out;
    if (rc == SQLITE_ROW) out = q.Blob(0);
    q.Reset();
    if (rc == SQLITE_DONE)
      return Status::NotFound("no stored step " + std::to_string(seq) + " of " + user);
    if (rc != SQLITE_ROW) return Error("reading an undo step");
    return out;
  }

  Status PutSelection(const std::string& doc, const std::string& user,
                      const std::string& blob, std::uint64_t /*epoch: one server per directory*/) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    return PutSelectionLocked(doc, user, blob);
  }

  Status PutAnnotations(const std::string& doc,
                        const std::vector<AnnotationRow>& rows,
                        std::uint64_t /*epoch: one server per directory*/) override {
    if (rows.empty()) return Status::Ok();
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    SKL_RETURN_IF_ERROR(Done(S("BEGIN IMMEDIATE")));
    Status st = Status::Ok();
    for (const AnnotationRow& a : rows) {
      st = PutAnnotationLocked(doc, a);
      if (!st.ok()) break;
    }
    return Finish(st);
  }

  StatusOr<std::vector<AnnotationRow>> ListedAnnotations(const std::string& doc,
                                                         std::uint64_t revision,
                                                         std::uint64_t seq,
                                                         std::size_t limit) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    Stmt& q = S("SELECT seq,revision,time,user,kind,key,op,summary,nodes FROM annotations "
                "WHERE doc=? AND op<>'' AND (revision<? OR (revision=? AND (?=0 OR seq<=?))) "
                "ORDER BY revision DESC, seq DESC LIMIT ?");
    q.BindText(1, doc);
    q.Bind(2, static_cast<std::int64_t>(revision));
    q.Bind(3, static_cast<std::int64_t>(revision));
    q.Bind(4, static_cast<std::int64_t>(seq));
    q.Bind(5, static_cast<std::int64_t>(seq));
    q.Bind(6, static_cast<std::int64_t>(limit));
    std::vector<AnnotationRow> out;
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) {
      AnnotationRow a;
      a.seq = static_cast<std::uint64_t>(q.Int(0));
      a.revision = static_cast<std::uint64_t>(q.Int(1));
      a.time_ms = q.Int(2);
      a.user = q.Text(3);
      a.kind = static_cast<AnnotationRow::Kind>(q.Int(4));
      a.key = q.Text(5);
      a.op = q.Text(6);
      a.summary = q.Text(7);
      a.nodes = static_cast<std::uint64_t>(q.Int(8));
      out.push_back(std::move(a));
    }
    q.Reset();
    if (rc != SQLITE_DONE) return Error("reading the annotation journal");
    return out;
  }

  StatusOr<std::vector<AnnotationRow>> AnnotationsAt(const std::string& doc,
                                                     AnnotationRow::Kind kind,
                                                     std::uint64_t revision) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    // The last change per key at or before the revision (seq grows with time).
    Stmt& q = S("SELECT a.seq,a.revision,a.time,a.user,a.key,a.state FROM annotations a "
                "JOIN (SELECT key, MAX(seq) AS last FROM annotations "
                "WHERE doc=? AND kind=? AND revision<=? GROUP BY key) l ON a.seq = l.last "
                "WHERE length(a.state) > 0 ORDER BY a.key");
    q.BindText(1, doc);
    q.Bind(2, static_cast<std::int64_t>(kind));
    q.Bind(3, static_cast<std::int64_t>(revision));
    std::vector<AnnotationRow> out;
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) {
      AnnotationRow a;
      a.kind = kind;
      a.seq = static_cast<std::uint64_t>(q.Int(0));
      a.revision = static_cast<std::uint64_t>(q.Int(1));
      a.time_ms = q.Int(2);
      a.user = q.Text(3);
      a.key = q.Text(4);
      a.state = q.Blob(5);
      out.push_back(std::move(a));
    }
    q.Reset();
    if (rc != SQLITE_DONE) return Error("reading the annotation journal");
    return out;
  }

  Status PutShare(const std::string& doc, const std::string& user,
                  const std::string& role, std::uint64_t /*epoch: one server per directory*/) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    if (role.empty()) {
      Stmt& q = S("DELETE FROM shares WHERE doc=? AND user=?");
      q.BindText(1, doc);
      q.BindText(2, user);
      return Done(q);
    }
    Stmt& q = S("INSERT OR REPLACE INTO shares(doc,user,role) VALUES(?,?,?)");
    q.BindText(1, doc);
    q.BindText(2, user);
    q.BindText(3, role);
    return Done(q);
  }

  StatusOr<std::vector<std::pair<std::string, std::string>>> SharesOf(
      const std::string& user) override {
    std::lock_guard lock(mu_);
    SKL_RETURN_IF_ERROR(DrainLocked());
    std::vector<std::pair<std::string, std::string>> out;
    SKL_RETURN_IF_ERROR(
        Pairs("SELECT doc, role FROM shares WHERE user=? ORDER BY doc", user, &out));
    return out;
  }

  Status PutClipboard(const std::string& user, const std::string& blob) override {
    std::lock_guard lock(mu_);
    Stmt& q = S("INSERT OR REPLACE INTO clipboards(user,data) VALUES(?,?)");
    q.BindText(1, user);
    q.Bind(2, blob);
    return Done(q);
  }

  StatusOr<std::optional<std::string>> GetClipboard(const std::string& user) override {
    std::lock_guard lock(mu_);
    Stmt& q = S("SELECT data FROM clipboards WHERE user=?");
    q.BindText(1, user);
    int rc = sqlite3_step(q.get());
    std::optional<std::string> out;
    if (rc == SQLITE_ROW) out = q.Blob(0);
    q.Reset();
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Error("reading clipboard");
    return out;
  }

  Status PutMesh(const MeshRow& m) override {
    std::lock_guard lock(mu_);
    Stmt& q = S("INSERT OR IGNORE INTO meshes(id,name,info,data) VALUES(?,?,?,?)");
    q.BindText(1, m.id);
    q.BindText(2, m.name);
    q.Bind(3, m.info);
    q.Bind(4, m.data);
    return Done(q);
  }

  StatusOr<MeshRow> GetMesh(const std::string& id, bool with_data) override {
    std::lock_guard lock(mu_);
    Stmt& q = with_data ? S("SELECT id,name,info,data FROM meshes WHERE id=?")
                        : S("SELECT id,name,info,x'' FROM meshes WHERE id=?");
    q.BindText(1, id);
    int rc = sqlite3_step(q.get());
    MeshRow m;
    if (rc == SQLITE_ROW) m = {q.Text(0), q.Text(1), q.Blob(2), q.Blob(3)};
    q.Reset();
    if (rc == SQLITE_DONE) return Status::NotFound("no mesh " + id);
    if (rc != SQLITE_ROW) return Error("reading mesh");
    return m;
  }

  Status AddMeshUser(const std::string& mesh, const std::string& user) override {
    std::lock_guard lock(mu_);
    Stmt& q = S("INSERT OR IGNORE INTO mesh_users(mesh,user) VALUES(?,?)");
    q.BindText(1, mesh);
    q.BindText(2, user);
    return Done(q);
  }

  StatusOr<bool> IsMeshUser(const std::string& mesh, const std::string& user) override {
    std::lock_guard lock(mu_);
    Stmt& q = S("SELECT 1 FROM mesh_users WHERE mesh=? AND user=?");
    q.BindText(1, mesh);
    q.BindText(2, user);
    int rc = sqlite3_step(q.get());
    q.Reset();
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Error("reading mesh users");
    return rc == SQLITE_ROW;
  }

  // Creates the schema of a new store, upgrades an older one in place, and
  // refuses a newer one before changing anything in it.
  Status Init() {
    int version = 0;  // none: a new store (every version writes it at creation)
    {
      Stmt has_meta(db_, "SELECT 1 FROM sqlite_master WHERE type='table' AND name='meta'");
      int rc = sqlite3_step(has_meta.get());
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Error("reading the schema version");
      if (rc == SQLITE_ROW) {
        Stmt q(db_, "SELECT value FROM meta WHERE key='schema_version'");
        rc = sqlite3_step(q.get());
        if (rc == SQLITE_ROW) {
          version = std::atoi(q.Text(0).c_str());
          if (version < 1)
            return Status(StatusCode::kDataLoss, "the store has a bad schema version");
        } else if (rc != SQLITE_DONE) {
          return Error("reading the schema version");
        }
      }
    }
    if (version > kSchemaVersion)
      return Status::FailedPrecondition(
          "the store was written by a newer SkeletonLab (schema " + std::to_string(version) +
          ", this server knows " + std::to_string(kSchemaVersion) + "); refusing to open it");
    SKL_RETURN_IF_ERROR(Exec("PRAGMA journal_mode=WAL"));
    if (version == kSchemaVersion) return Exec(kSchema);
    SKL_RETURN_IF_ERROR(Exec("BEGIN IMMEDIATE"));
    Status st = [&]() -> Status {
      if (version == 0) {
        SKL_RETURN_IF_ERROR(Exec(kSchema));
      } else {
        for (const Migration& m : kMigrations) {
          if (m.to <= version) continue;
          Status step = Exec(m.sql);
          if (!step.ok())
            return Status(step.code(), "upgrading the store to schema " + std::to_string(m.to) +
                                           ": " + step.message());
        }
        SKL_RETURN_IF_ERROR(Exec(kSchema));
      }
      return Exec("INSERT OR REPLACE INTO meta(key,value) VALUES('schema_version','" +
                  std::to_string(kSchemaVersion) + "')");
    }();
    if (!st.ok()) {
      Exec("ROLLBACK").ok();
      return st;
    }
    SKL_RETURN_IF_ERROR(Exec("COMMIT"));
    if (version != 0) upgraded_from_ = version;
    return Status::Ok();
  }

  // The schema version the store had before Init upgraded it (0: none).
  int upgraded_from() const { return upgraded_from_; }

  Status QuickCheck() {
    Stmt q(db_, "PRAGMA quick_check");
    if (q.get() == nullptr) return Error("checking the store");
    int rc = sqlite3_step(q.get());
    if (rc != SQLITE_ROW) return Error("checking the store");
    std::string verdict = q.Text(0);
    if (verdict != "ok") return Status(StatusCode::kDataLoss, "the store is corrupt: " + verdict);
    return Status::Ok();
  }

  Status Exec(const std::string& sql) {
    char* err = nullptr;
    int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
    if (rc == SQLITE_OK) return Status::Ok();
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    return Classify(rc, msg);
  }

 private:
  static Status Classify(int rc, const std::string& msg) {
    int primary = rc & 0xff;
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
      return Status(StatusCode::kDataLoss, "the store is corrupt: " + msg);
    if (primary == SQLITE_FULL)
      return Status::ResourceExhausted("the store's disk is full: " + msg);
    return Status::Internal("store: " + msg);
  }
  Status Error(const std::string& what) { return Classify(sqlite3_errcode(db_), what + ": " + sqlite3_errmsg(db_)); }

  Stmt& S(const char* sql) {
    auto it = statements_.find(sql);
    if (it == statements_.end())
      it = statements_.emplace(sql, std::make_unique<Stmt>(db_, sql)).first;
    return *it->second;
  }

  Status Done(Stmt& q) {
    if (q.get() == nullptr) return Error("preparing a statement");
    int rc = sqlite3_step(q.get());
    q.Reset();
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) return Error("writing");
    return Status::Ok();
  }

  Status Finish(const Status& st) {
    if (!st.ok()) {
      Done(S("ROLLBACK")).ok();
      return st;
    }
    return Done(S("COMMIT"));
  }

  // A row from the columns of SKL_DOCUMENT_COLUMNS.
  DocumentRow ReadDoc(Stmt& q) {
    DocumentRow r;
    r.id = q.Text(0);
    r.name = q.Text(1);
    r.owner = q.Text(2);
    r.create_time_ms = q.Int(3);
    r.update_time_ms = q.Int(4);
    r.revision = static_cast<std::uint64_t>(q.Int(5));
    r.mesh = q.Text(6);
    r.nodes = static_cast<std::uint64_t>(q.Int(7));
    // Counts of another revision than the row's are not its counts.
    if (sqlite3_column_type(q.get(), 17) != SQLITE_NULL &&
        static_cast<std::uint64_t>(q.Int(17)) == r.revision) {
      auto u = [&](int c) { return static_cast<std::uint64_t>(q.Int(c)); };
      DocumentCounts& c = r.counts.emplace();
      c.links = u(8);
      c.components = u(9);
      c.loops = u(10);
      c.branches = u(11);
      c.leaf = u(12);
      c.joint = u(13);
      c.branching = u(14);
      c.articulation = u(15);
      c.isolated = u(16);
    }
    return r;
  }

  // Binds the columns links .. counts_revision from `first` on: `counts` as
  // of `revision`, or none.
  static void BindCounts(Stmt& q, int first, std::uint64_t revision,
                         const std::optional<DocumentCounts>& counts) {
    DocumentCounts c = counts.value_or(DocumentCounts{});
    int i = first;
    for (std::uint64_t v : {c.links, c.components, c.loops, c.branches, c.leaf, c.joint,
                            c.branching, c.articulation, c.isolated})
      q.Bind(i++, static_cast<std::int64_t>(v));
    if (counts) {
      q.Bind(i, static_cast<std::int64_t>(revision));
    } else {
      sqlite3_bind_null(q.get(), i);
    }
  }

  Status InsertRevision(const std::string& doc, const RevisionRow& r) {
    Stmt& q = S("INSERT INTO revisions(doc,revision,author,time,op,kind,summary,delta,"
                "of_revision) VALUES(?,?,?,?,?,?,?,?,?)");
    q.BindText(1, doc);
    q.Bind(2, static_cast<std::int64_t>(r.revision));
    q.BindText(3, r.author);
    q.Bind(4, r.time_ms);
    q.BindText(5, r.op);
    q.BindText(6, r.kind);
    q.BindText(7, r.summary);
    q.Bind(8, r.delta);
    if (r.of_revision) {
      q.Bind(9, static_cast<std::int64_t>(*r.of_revision));
    } else {
      sqlite3_bind_null(q.get(), 9);
    }
    return Done(q);
  }

  Status InsertSnapshot(const std::string& doc, std::uint64_t revision, const std::string& blob) {
    Stmt& q = S("INSERT OR REPLACE INTO snapshots(doc,revision,skeleton) VALUES(?,?,?)");
    q.BindText(1, doc);
    q.Bind(2, static_cast<std::int64_t>(revision));
    q.BindStatic(3, blob);
    return Done(q);
  }

  Status ApplyStack(const std::string& doc, const StackChange& c) {
    switch (c.kind) {
      case StackChange::Kind::kPut: {
        Stmt& q = S("INSERT OR REPLACE INTO stacks(doc,user,stack,seq,step) VALUES(?,?,?,?,?)");
        q.BindText(1, doc);
        q.BindText(2, c.user);
        q.Bind(3, c.stack);
        q.Bind(4, static_cast<std::int64_t>(c.seq));
        q.Bind(5, c.step);
        return Done(q);
      }
      case StackChange::Kind::kDelete: {
        Stmt& q = S("DELETE FROM stacks WHERE doc=? AND user=? AND stack=? AND seq=?");
        q.BindText(1, doc);
        q.BindText(2, c.user);
        q.Bind(3, c.stack);
        q.Bind(4, static_cast<std::int64_t>(c.seq));
        return Done(q);
      }
      case StackChange::Kind::kDeleteThrough: {
        Stmt& q = S("DELETE FROM stacks WHERE doc=? AND user=? AND stack=? AND seq<=?");
        q.BindText(1, doc);
        q.BindText(2, c.user);
        q.Bind(3, c.stack);
        q.Bind(4, static_cast<std::int64_t>(c.seq));
        return Done(q);
      }
      case StackChange::Kind::kClear: {
        Stmt& q = S("DELETE FROM stacks WHERE doc=? AND user=? AND stack=?");
        q.BindText(1, doc);
        q.BindText(2, c.user);
        q.Bind(3, c.stack);
        return Done(q);
      }
    }
    return Status::Internal("bad stack change");
  }

  Status UpdateRowLocked(const std::string& id, std::uint64_t revision,
                         std::int64_t update_time_ms, std::uint64_t nodes,
                         const std::optional<DocumentCounts>& counts) {
    if (!counts) {
      // The stored counts stay, as of their older revision: ReadDoc and
      // DocumentsBehindTheirRevisions treat them as unknown.
      Stmt& d = S("UPDATE documents SET revision=?, update_time=MAX(update_time, ?), nodes=? "
                  "WHERE id=?");
      d.Bind(1, static_cast<std::int64_t>(revision));
      d.Bind(2, update_time_ms);
      d.Bind(3, static_cast<std::int64_t>(nodes));
      d.BindText(4, id);
      return Done(d);
    }
    Stmt& d = S("UPDATE documents SET revision=?, update_time=MAX(update_time, ?), nodes=?, "
                "links=?, components=?, loops=?, branches=?, leaf=?, joint=?, branching=?, "
                "articulation=?, isolated=?, counts_revision=? WHERE id=?");
    d.Bind(1, static_cast<std::int64_t>(revision));
    d.Bind(2, update_time_ms);
    d.Bind(3, static_cast<std::int64_t>(nodes));
    BindCounts(d, 4, revision, counts);
    d.BindText(14, id);
    return Done(d);
  }

  // The annotation's current state (an empty one deletes its row) and its
  // journal entry.
  Status PutAnnotationLocked(const std::string& doc, const AnnotationRow& a) {
    const bool comment = a.kind == AnnotationRow::Kind::kComment;
    Stmt& q = a.state.empty()
                  ? (comment ? S("DELETE FROM comments WHERE doc=? AND id=?")
                             : S("DELETE FROM reviews WHERE doc=? AND user=?"))
                  : (comment ? S("INSERT OR REPLACE INTO comments(doc,id,data) VALUES(?,?,?)")
                             : S("INSERT OR REPLACE INTO reviews(doc,user,marks) VALUES(?,?,?)"));
    q.BindText(1, doc);
    q.BindText(2, a.key);
    if (!a.state.empty()) q.Bind(3, a.state);
    SKL_RETURN_IF_ERROR(Done(q));
    Stmt& j = S("INSERT INTO annotations(doc,revision,time,user,kind,key,op,summary,nodes,state) "
                "VALUES(?,?,?,?,?,?,?,?,?,?)");
    j.BindText(1, doc);
    j.Bind(2, static_cast<std::int64_t>(a.revision));
    j.Bind(3, a.time_ms);
    j.BindText(4, a.user);
    j.Bind(5, static_cast<std::int64_t>(a.kind));
    j.BindText(6, a.key);
    j.BindText(7, a.op);
    j.BindText(8, a.summary);
    j.Bind(9, static_cast<std::int64_t>(a.nodes));
    j.Bind(10, a.state);
    return Done(j);
  }

  Status PutSelectionLocked(const std::string& doc, const std::string& user,
                            const std::string& blob) {
    Stmt& q = S("INSERT OR REPLACE INTO selections(doc,user,state) VALUES(?,?,?)");
    q.BindText(1, doc);
    q.BindText(2, user);
    q.Bind(3, blob);
    return Done(q);
  }

  StatusOr<std::vector<RevisionRow>> RevisionsLocked(const std::string& doc, std::uint64_t from,
                                                     std::uint64_t to) {
    std::vector<RevisionRow> out;
    if (from > to) return out;
    Stmt& q = S("SELECT revision,author,time,op,kind,summary,delta,of_revision FROM revisions "
                "WHERE doc=? AND revision>=? AND revision<=? ORDER BY revision");
    q.BindText(1, doc);
    q.Bind(2, static_cast<std::int64_t>(from));
    q.Bind(3, static_cast<std::int64_t>(to));
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) {
      RevisionRow r;
      r.revision = static_cast<std::uint64_t>(q.Int(0));
      r.author = q.Text(1);
      r.time_ms = q.Int(2);
      r.op = q.Text(3);
      r.kind = q.Text(4);
      r.summary = q.Text(5);
      r.delta = q.Blob(6);
      if (sqlite3_column_type(q.get(), 7) != SQLITE_NULL)
        r.of_revision = static_cast<std::uint64_t>(q.Int(7));
      out.push_back(std::move(r));
    }
    q.Reset();
    if (rc != SQLITE_DONE) return Error("reading revisions");
    return out;
  }

  Status Pairs(const char* sql, const std::string& id,
               std::vector<std::pair<std::string, std::string>>* out) {
    Stmt& q = S(sql);
    q.BindText(1, id);
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) out->emplace_back(q.Text(0), q.Blob(1));
    q.Reset();
    if (rc != SQLITE_DONE) return Error("reading");
    return Status::Ok();
  }

  Status CommitLocked(const CommitRecord& r) {
    SKL_RETURN_IF_ERROR(InsertRevision(r.document, r.revision));
    if (r.write_row)
      SKL_RETURN_IF_ERROR(UpdateRowLocked(r.document, r.revision.revision, r.update_time_ms,
                                          r.nodes, r.counts));
    for (const StackChange& c : r.stack_changes) SKL_RETURN_IF_ERROR(ApplyStack(r.document, c));
    for (const auto& [user, blob] : r.selections)
      SKL_RETURN_IF_ERROR(PutSelectionLocked(r.document, user, blob));
    for (const AnnotationRow& a : r.annotations)
      SKL_RETURN_IF_ERROR(PutAnnotationLocked(r.document, a));
    if (!r.request_id.empty()) {
      Stmt& q = S("INSERT OR REPLACE INTO requests(doc,user,request_id,revision,response) "
                  "VALUES(?,?,?,?,?)");
      q.BindText(1, r.document);
      q.BindText(2, r.request_user);
      q.BindText(3, r.request_id);
      q.Bind(4, static_cast<std::int64_t>(r.revision.revision));
      q.Bind(5, r.request_response);
      SKL_RETURN_IF_ERROR(Done(q));
      Stmt& trim = S("DELETE FROM requests WHERE doc=? AND revision < ?");
      trim.BindText(1, r.document);
      trim.Bind(2, static_cast<std::int64_t>(r.revision.revision) - kRequestsKept);
      SKL_RETURN_IF_ERROR(Done(trim));
    }
    if (r.snapshot) SKL_RETURN_IF_ERROR(InsertSnapshot(r.document, r.snapshot_revision, *r.snapshot));
    return Status::Ok();
  }

  void WriteGroup(const std::vector<const CommitRecord*>& group, std::vector<Status>* out) {
    out->assign(group.size(), Status::Ok());
    std::vector<std::size_t> direct, journaled;
    for (std::size_t i = 0; i < group.size(); ++i)
      (journaling_ && !group[i]->snapshot ? journaled : direct).push_back(i);
    if (!direct.empty()) {
      std::vector<const CommitRecord*> records;
      for (std::size_t i : direct) records.push_back(group[i]);
      std::vector<Status> statuses;
      {
        std::lock_guard lock(mu_);
        if (Status st = DrainLocked(); !st.ok()) {
          statuses.assign(records.size(), st);
        } else {
          WriteInOneTransaction(
              records, "BEGIN IMMEDIATE",
              [this](const std::string& sql) { return Done(S(sql.c_str())); },
              [this](const CommitRecord& one) { return CommitLocked(one); }, &statuses);
        }
      }
      std::lock_guard lock(journal_mu_);
      for (std::size_t k = 0; k < direct.size(); ++k) {
        (*out)[direct[k]] = statuses[k];
        if (!statuses[k].ok()) continue;
        const CommitRecord& r = *records[k];
        if (auto it = latest_revision_.find(r.document); it != latest_revision_.end())
          it->second = std::max(it->second, r.revision.revision);
      }
    }
    if (journaled.empty()) return;
    // While the backlog cannot be written into SQLite (a full disk), commits
    // are refused: nothing is acknowledged that the database cannot take.
    if (backlog_failed_.load()) {
      std::lock_guard lock(mu_);
      if (Status st = DrainLocked(); !st.ok()) {
        for (std::size_t i : journaled) (*out)[i] = st;
        return;
      }
    }
    // A journaled record must be one SQLite will take: its revision must be
    // new (the one constraint a commit can break), checked against each
    // document's latest revision, read once per document and kept.
    for (std::size_t i : journaled) {
      const std::string& doc = group[i]->document;
      {
        std::lock_guard lock(journal_mu_);
        if (latest_revision_.count(doc)) continue;
      }
      StatusOr<std::uint64_t> latest = [&]() -> StatusOr<std::uint64_t> {
        std::lock_guard lock(mu_);
        SKL_RETURN_IF_ERROR(DrainLocked());
        return LatestRevisionLocked(doc);
      }();
      if (!latest.ok()) {
        (*out)[i] = latest.status();
        continue;
      }
      std::lock_guard lock(journal_mu_);
      std::uint64_t& known = latest_revision_[doc];
      known = std::max(known, *latest);
    }
    std::vector<std::size_t> taken;
    std::vector<std::string> bytes;
    std::vector<std::string_view> views;
    bytes.reserve(journaled.size());
    for (std::size_t i : journaled)
      if ((*out)[i].ok()) bytes.push_back(EncodeCommitRecord(*group[i]));
    bool wake = false, overfull = false;
    {
      std::lock_guard lock(journal_mu_);
      std::size_t b = 0;
      std::vector<std::string> accepted;
      std::map<std::string, std::uint64_t> latest_after;
      for (std::size_t i : journaled) {
        if (!(*out)[i].ok()) continue;
        const CommitRecord& r = *group[i];
        auto it = latest_after.find(r.document);
        auto known = latest_revision_.find(r.document);
        if (it == latest_after.end() && known == latest_revision_.end()) {
          // Deleted meanwhile (DeleteDocument forgets it): nothing to commit to.
          (*out)[i] = Status::NotFound("store: document " + r.document + " was deleted");
          ++b;
          continue;
        }
        std::uint64_t latest = it != latest_after.end() ? it->second : known->second;
        if (r.revision.revision <= latest) {
          (*out)[i] = Status::Internal("store: revision " + std::to_string(r.revision.revision) +
                                       " of document " + r.document +
                                       " is not after its latest stored revision " +
                                       std::to_string(latest));
          ++b;
          continue;
        }
        latest_after[r.document] = r.revision.revision;
        taken.push_back(i);
        accepted.push_back(std::move(bytes[b++]));
      }
      if (accepted.empty()) return;
      for (const std::string& a : accepted) views.push_back(a);
      std::vector<std::uint64_t> seqs;
      if (Status st = journal_->Append(views, &seqs); !st.ok()) {
        for (std::size_t i : taken) (*out)[i] = st;
        return;
      }
      for (const auto& [doc, revision] : latest_after) latest_revision_[doc] = revision;
      for (std::size_t k = 0; k < accepted.size(); ++k) {
        pending_bytes_ += accepted[k].size();
        pending_.push_back({seqs[k], std::move(accepted[k])});
      }
      wake = applier_sleeping_ || pending_.size() >= kApplyBatch;
      overfull = pending_.size() > kMaxPending || pending_bytes_ > kMaxPendingBytes;
    }
    if (wake) journal_cv_.notify_one();
    // The applier fell behind: this writer helps (the records are durable
    // already; a failure here is the applier's to retry).
    if (overfull) {
      std::lock_guard lock(mu_);
      DrainLocked().ok();
    }
  }

  // Writes every journaled record that SQLite does not hold yet, in one
  // transaction that also records the last one's seq, and empties the journal
  // file once nothing is pending and it has grown. On a failure the records
  // stay pending (in order) and new commits are refused until a drain works.
  // REQUIRES: mu_ held.
  Status DrainLocked() {
    std::vector<CommitJournal::Entry> batch;
    {
      std::lock_guard lock(journal_mu_);
      if (pending_.empty()) return Status::Ok();
      batch.reserve(pending_.size());
      for (CommitJournal::Entry& e : pending_) batch.push_back(std::move(e));
      pending_.clear();
      pending_bytes_ = 0;
    }
    Status st = ApplyLocked(batch);
    std::size_t applied = 0;
    {
      std::lock_guard lock(journal_mu_);
      if (!st.ok()) {
        for (auto it = batch.rbegin(); it != batch.rend(); ++it) {
          pending_bytes_ += it->record.size();
          pending_.push_front(std::move(*it));
        }
        if (!backlog_failed_.exchange(true))
          Log(LogLevel::kError, "journaled commits not written into the store; edits are refused",
              {{"records", std::to_string(pending_.size())}, {"error", st.ToString()}});
        return Status(st.code(), "the store cannot take the journal's " +
                                     std::to_string(pending_.size()) + " records: " +
                                     st.message());
      }
      if (backlog_failed_.exchange(false))
        Log(LogLevel::kInfo, "journaled commits written into the store; edits are taken again");
      if (pending_.empty() && journal_->bytes() >= kClearJournalBytes) {
        if (Status cleared = journal_->Clear(); !cleared.ok())
          Log(LogLevel::kWarning, "journal not emptied", {{"error", cleared.ToString()}});
      }
    }
    for (const CommitJournal::Entry& e : batch) applied += e.record.size();
    // A large import's record was held until now: its memory goes back.
    if (applied >= kTrimAfterBytes) {
      std::vector<CommitJournal::Entry>().swap(batch);
      malloc_trim(0);
    }
    return Status::Ok();
  }

  void ForgetLatestRevision(const std::string& doc) {
    std::lock_guard lock(journal_mu_);
    latest_revision_.erase(doc);
  }

  StatusOr<std::uint64_t> LatestRevisionLocked(const std::string& doc) {
    Stmt& q = S("SELECT MAX(revision) FROM revisions WHERE doc=?");
    q.BindText(1, doc);
    int rc = sqlite3_step(q.get());
    std::uint64_t latest = 0;
    if (rc == SQLITE_ROW && sqlite3_column_type(q.get(), 0) != SQLITE_NULL)
      latest = static_cast<std::uint64_t>(q.Int(0));
    q.Reset();
    if (rc != SQLITE_ROW) return Error("reading the latest revision of " + doc);
    return latest;
  }

  Status ApplyLocked(const std::vector<CommitJournal::Entry>& batch) {
    SKL_RETURN_IF_ERROR(Done(S("BEGIN IMMEDIATE")));
    Status st = [&]() -> Status {
      for (const CommitJournal::Entry& e : batch) {
        if (IsCreateRecord(e.record)) {
          SKL_ASSIGN_OR_RETURN(CreateRecord c, DecodeCreateRecord(e.record));
          SKL_RETURN_IF_ERROR(CreateLocked(c.row, c.first, c.snapshot));
          continue;
        }
        SKL_ASSIGN_OR_RETURN(CommitRecord r, DecodeCommitRecord(e.record));
        SKL_RETURN_IF_ERROR(CommitLocked(r));
      }
      Stmt& q = S("INSERT OR REPLACE INTO meta(key,value) VALUES('journal_seq',?)");
      q.BindText(1, std::to_string(batch.back().seq));
      return Done(q);
    }();
    if (!st.ok()) {
      Done(S("ROLLBACK")).ok();
      return st;
    }
    if (Status end = Done(S("COMMIT")); !end.ok()) {
      Done(S("ROLLBACK")).ok();
      return end;
    }
    return Status::Ok();
  }

  // The applier: writes pending records into SQLite shortly after they are
  // journaled, letting those that arrive within kLinger share a transaction
  // (one page write for many edits of a document).
  void ApplierLoop() {
    std::unique_lock lock(journal_mu_);
    while (!stop_) {
      if (pending_.empty()) {
        applier_sleeping_ = true;
        journal_cv_.wait(lock, [&] { return stop_ || !pending_.empty(); });
        applier_sleeping_ = false;
        continue;
      }
      journal_cv_.wait_for(lock, kLinger, [&] { return stop_ || pending_.size() >= kApplyBatch; });
      lock.unlock();
      Status st = Status::Ok();
      {
        std::lock_guard db(mu_);
        st = DrainLocked();
      }
      lock.lock();
      // A failing store (a full disk) is tried again a little later; commits
      // meanwhile are refused (WriteGroup).
      if (!st.ok()) journal_cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return stop_; });
    }
  }

 public:
  // Opens the journal beside the database, writes into SQLite the records an
  // earlier process journaled but did not write (a crash, kill -9), and
  // starts the applier. `journaling`: new commits go through the journal.
  Status OpenJournal(const std::string& path, bool journaling) {
    std::uint64_t applied = 0;
    {
      Stmt q(db_, "SELECT value FROM meta WHERE key='journal_seq'");
      int rc = sqlite3_step(q.get());
      if (rc == SQLITE_ROW) applied = std::strtoull(q.Text(0).c_str(), nullptr, 10);
      else if (rc != SQLITE_DONE) return Error("reading the journal position");
    }
    std::vector<CommitJournal::Entry> unapplied;
    SKL_ASSIGN_OR_RETURN(journal_, CommitJournal::Open(path, applied, &unapplied));
    std::size_t n = unapplied.size();
    {
      std::lock_guard lock(mu_);
      for (CommitJournal::Entry& e : unapplied) {
        pending_bytes_ += e.record.size();
        pending_.push_back(std::move(e));
      }
      if (Status st = DrainLocked(); !st.ok())
        return Status(st.code(), "the journal " + path + " holds " + std::to_string(n) +
                                     " commits the store cannot take: " + st.message());
      if (Status st = journal_->Clear(); !st.ok()) return st;
    }
    if (n > 0)
      Log(LogLevel::kInfo, "journaled commits recovered", {{"path", path}, {"commits", std::to_string(n)}});
    journaling_ = journaling;
    if (journaling_)
      applier_ = std::thread([this] {
        // Below the threads that answer calls: on a busy machine the applier
        // takes what they leave (and the committers help past kMaxPending).
        setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
        ApplierLoop();
      });
    return Status::Ok();
  }

  // Stops the applier and writes what is pending (a clean shutdown leaves an
  // empty journal).
  void CloseJournal() {
    {
      std::lock_guard lock(journal_mu_);
      stop_ = true;
    }
    journal_cv_.notify_all();
    if (applier_.joinable()) applier_.join();
    if (!journal_) return;
    std::lock_guard lock(mu_);
    if (Status st = DrainLocked(); !st.ok()) {
      Log(LogLevel::kError, "journaled commits left for the next start", {{"error", st.ToString()}});
      return;
    }
    if (Status st = journal_->Clear(); !st.ok())
      Log(LogLevel::kWarning, "journal not emptied", {{"error", st.ToString()}});
  }

 private:
  // Records that arrive within kLinger of each other share a transaction;
  // kApplyBatch of them wake the applier at once.
  static constexpr auto kLinger = std::chrono::milliseconds(50);
  static constexpr std::size_t kApplyBatch = 256;
  // Past these the committing writers help the applier.
  static constexpr std::size_t kMaxPending = 8192;
  static constexpr std::size_t kMaxPendingBytes = 64u << 20;
  // After writing this much, the freed records' memory is given back.
  static constexpr std::size_t kTrimAfterBytes = 16u << 20;
  // The journal file is emptied when nothing is pending and it has passed this.
  static constexpr std::uint64_t kClearJournalBytes = 4u << 20;

  std::mutex mu_;  // the connection; taken before journal_mu_ when both are
  sqlite3* db_;
  GroupCommit group_;
  // The journal, and its records not in SQLite yet, in seq order.
  std::mutex journal_mu_;
  std::condition_variable journal_cv_;
  std::unique_ptr<CommitJournal> journal_;
  std::deque<CommitJournal::Entry> pending_;
  std::size_t pending_bytes_ = 0;
  std::atomic<bool> backlog_failed_{false};
  // Each journaled document's latest revision, stored or pending.
  std::map<std::string, std::uint64_t> latest_revision_;
  bool journaling_ = false;
  bool applier_sleeping_ = false;
  bool stop_ = false;
  std::thread applier_;
  int lock_fd_;
  int upgraded_from_ = 0;
  std::map<std::string, std::unique_ptr<Stmt>> statements_;
};

}  // namespace

StatusOr<std::unique_ptr<Store>> OpenSqliteStore(const std::string& data_dir, SyncMode sync) {
  std::error_code ec;
  std::filesystem::create_directories(data_dir, ec);
  if (ec)
    return Status::FailedPrecondition("cannot create the data directory " + data_dir + ": " +
                                      ec.message());
  std::string lock_path = data_dir + "/LOCK";
  int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    return Status::FailedPrecondition("cannot open " + lock_path + ": " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return Status::FailedPrecondition("another skeletonlab-server is using the data directory " +
                                      data_dir + " (it holds " + lock_path + ")");
  }
  std::string path = data_dir + "/skeletonlab.db";
  sqlite3* db = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &db,
                           SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                           nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    close(fd);
    return Status::FailedPrecondition("cannot open the store " + path + ": " + msg);
  }
  sqlite3_busy_timeout(db, 5000);
  auto store = std::make_unique<SqliteStore>(db, fd);
  // One server per data directory (the LOCK file), so it holds the database's
  // locks for its lifetime: no fcntl calls per transaction, and the WAL index
  // lives in memory instead of a shared-memory file. Set before the first read.
  Status st = store->Exec("PRAGMA locking_mode=EXCLUSIVE");
  // A file that is not a database, or a damaged one, fails here: refuse it.
  if (st.ok()) st = store->QuickCheck();
  if (st.ok()) st = store->Init();
  if (st.ok() && store->upgraded_from() != 0)
    Log(LogLevel::kInfo, "store upgraded",
        {{"path", path},
         {"from_schema", std::to_string(store->upgraded_from())},
         {"to_schema", std::to_string(kSchemaVersion)}});
  if (st.ok())
    st = store->Exec(sync == SyncMode::kFull ? "PRAGMA synchronous=FULL"
                                             : "PRAGMA synchronous=NORMAL");
  // Checkpoints copy the WAL into the database inside a commit; fewer and
  // larger ones (the same hot pages are rewritten by most edits) keep edits
  // quick. The WAL grows to about 32 MiB before one.
  if (st.ok()) st = store->Exec("PRAGMA wal_autocheckpoint=8192");
  if (st.ok()) st = store->OpenJournal(data_dir + "/skeletonlab.journal", sync == SyncMode::kNormal);
  if (!st.ok()) {
    if (st.code() == StatusCode::kInternal)
      st = Status(StatusCode::kDataLoss, "the store " + path + " is unreadable: " + st.message());
    return Status(st.code(), st.message() + " (the store was left untouched)");
  }
  return std::unique_ptr<Store>(std::move(store));
}

}  // namespace skeletonlab::server
