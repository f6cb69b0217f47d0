// The PostgreSQL store (libpq): the same tables and blobs as the SQLite store,
// one connection for documents guarded by a mutex (and one for leases),
// statements prepared once, every value sent and read in binary. Commits go through group commit
// (store/group_commit.h). Several servers may share the database: each
// document is leased to one of them at a time (table leases), and every write
// of a document's rows checks, in its own transaction, that the writer still
// holds the lease it took (fencing; docs/instances.md).
#include <arpa/inet.h>
#include <libpq-fe.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>

#include "log.h"
#include "store/group_commit.h"
#include "store/store.h"

namespace skeletonlab::server {
namespace {

// The schema's version, in meta.schema_version (this store's own numbering).
//   1  the first: documents, revisions, snapshots, stacks, selections,
//      comments, shares, requests, clipboards, meshes, mesh users, reviews and
//      the annotation journal, as in SQLite schema 5
//   2  leases: which server instance holds which document
constexpr int kSchemaVersion = 2;

// Text compares byte by byte (COLLATE "C"), as in SQLite, whatever the
// database's collation: listings keep one order on both stores.
const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT COLLATE "C" PRIMARY KEY, value TEXT COLLATE "C" NOT NULL);
CREATE TABLE IF NOT EXISTS documents(
  id TEXT COLLATE "C" PRIMARY KEY, name TEXT COLLATE "C" NOT NULL, owner TEXT COLLATE "C" NOT NULL,
  create_time BIGINT NOT NULL, update_time BIGINT NOT NULL,
  revision BIGINT NOT NULL, mesh TEXT COLLATE "C" NOT NULL DEFAULT '', nodes BIGINT NOT NULL DEFAULT 0,
  links BIGINT NOT NULL DEFAULT 0, components BIGINT NOT NULL DEFAULT 0,
  loops BIGINT NOT NULL DEFAULT 0, branches BIGINT NOT NULL DEFAULT 0,
  leaf BIGINT NOT NULL DEFAULT 0, joint BIGINT NOT NULL DEFAULT 0,
  branching BIGINT NOT NULL DEFAULT 0, articulation BIGINT NOT NULL DEFAULT 0,
  isolated BIGINT NOT NULL DEFAULT 0, counts_revision BIGINT);
CREATE TABLE IF NOT EXISTS revisions(
  doc TEXT COLLATE "C" NOT NULL, revision BIGINT NOT NULL, author TEXT COLLATE "C" NOT NULL, time BIGINT NOT NULL,
  op TEXT COLLATE "C" NOT NULL, kind TEXT COLLATE "C" NOT NULL, summary TEXT COLLATE "C" NOT NULL, delta BYTEA NOT NULL,
  of_revision BIGINT, PRIMARY KEY(doc, revision));
CREATE TABLE IF NOT EXISTS snapshots(
  doc TEXT COLLATE "C" NOT NULL, revision BIGINT NOT NULL, skeleton BYTEA NOT NULL,
  PRIMARY KEY(doc, revision));
CREATE TABLE IF NOT EXISTS stacks(
  doc TEXT COLLATE "C" NOT NULL, usr TEXT COLLATE "C" NOT NULL, stack BIGINT NOT NULL, seq BIGINT NOT NULL,
  step BYTEA NOT NULL, PRIMARY KEY(doc, usr, stack, seq));
CREATE TABLE IF NOT EXISTS selections(
  doc TEXT COLLATE "C" NOT NULL, usr TEXT COLLATE "C" NOT NULL, state BYTEA NOT NULL, PRIMARY KEY(doc, usr));
CREATE TABLE IF NOT EXISTS comments(
  doc TEXT COLLATE "C" NOT NULL, id TEXT COLLATE "C" NOT NULL, data BYTEA NOT NULL, PRIMARY KEY(doc, id));
CREATE TABLE IF NOT EXISTS shares(
  doc TEXT COLLATE "C" NOT NULL, usr TEXT COLLATE "C" NOT NULL, role TEXT COLLATE "C" NOT NULL, PRIMARY KEY(doc, usr));
CREATE INDEX IF NOT EXISTS shares_by_user ON shares(usr);
CREATE TABLE IF NOT EXISTS requests(
  doc TEXT COLLATE "C" NOT NULL, usr TEXT COLLATE "C" NOT NULL, request_id TEXT COLLATE "C" NOT NULL, revision BIGINT NOT NULL,
  response BYTEA NOT NULL, PRIMARY KEY(doc, usr, request_id));
CREATE TABLE IF NOT EXISTS clipboards(usr TEXT COLLATE "C" PRIMARY KEY, data BYTEA NOT NULL);
CREATE TABLE IF NOT EXISTS meshes(
  id TEXT COLLATE "C" PRIMARY KEY, name TEXT COLLATE "C" NOT NULL, info BYTEA NOT NULL, data BYTEA NOT NULL);
CREATE TABLE IF NOT EXISTS mesh_users(
  mesh TEXT COLLATE "C" NOT NULL, usr TEXT COLLATE "C" NOT NULL, PRIMARY KEY(mesh, usr));
CREATE TABLE IF NOT EXISTS reviews(
  doc TEXT COLLATE "C" NOT NULL, usr TEXT COLLATE "C" NOT NULL, marks BYTEA NOT NULL, PRIMARY KEY(doc, usr));
CREATE TABLE IF NOT EXISTS annotations(
  seq BIGSERIAL PRIMARY KEY, doc TEXT COLLATE "C" NOT NULL, revision BIGINT NOT NULL,
  time BIGINT NOT NULL, usr TEXT COLLATE "C" NOT NULL, kind BIGINT NOT NULL, key TEXT COLLATE "C" NOT NULL,
  op TEXT COLLATE "C" NOT NULL, summary TEXT COLLATE "C" NOT NULL, nodes BIGINT NOT NULL, state BYTEA NOT NULL);
CREATE INDEX IF NOT EXISTS annotations_by_revision ON annotations(doc, revision, seq);
CREATE TABLE IF NOT EXISTS leases(
  doc TEXT COLLATE "C" PRIMARY KEY, holder TEXT COLLATE "C" NOT NULL, address TEXT COLLATE "C" NOT NULL,
  epoch BIGINT NOT NULL, expires BIGINT NOT NULL);
)sql";

// The upgrades from version `to` - 1 to `to`. (2 adds a table, which kSchema
// creates when absent.)
struct Migration {
  int to;
  const char* sql;
};
const Migration kMigrations[] = {{1, ""}, {2, ""}};

// The database's clock in milliseconds: lease expiries are read and written
// by one clock, whatever the instances' clocks say.
// The lock servers take while they read or write the schema (transaction
// level: released when the transaction ends).
// (Not the key of schema 1's session lock, which a server of that version
// holds for as long as it runs.)
constexpr std::int64_t kSchemaLock = 0x736b6c61625f73;  // "sklab_s"

#define SKL_NOW_MS "(extract(epoch from clock_timestamp()) * 1000)::bigint"

std::string RandomInstanceId() {
  static const char kHex[] = "0123456789abcdef";
  std::random_device rd;
  std::mt19937_64 rng((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
  std::string id;
  for (int i = 0; i < 16; ++i) id.push_back(kHex[rng() % 16]);
  return id;
}

Status LeaseLost(const std::string& doc) {
  return Status::Unavailable("this server instance no longer holds document " + doc +
                                    "; another one took it over")
      .WithReason("LEASE_LOST");
}

#define SKL_DOCUMENT_COLUMNS                                                           \
  "id,name,owner,create_time,update_time,revision,mesh,nodes,links,components,loops," \
  "branches,leaf,joint,branching,articulation,isolated,counts_revision"

constexpr std::size_t kRequestsKept = 1000;

// One parameter, in binary: text and bytea as their bytes, integers as 8
// bytes in network order, or NULL.
struct Param {
  enum class Type { kText, kBytes, kInt, kNull };
  Type type;
  std::string bytes;
  static Param Text(const std::string& s) { return {Type::kText, s}; }
  static Param Bytes(const std::string& s) { return {Type::kBytes, s}; }
  static Param Int(std::int64_t v) {
    std::uint64_t u = static_cast<std::uint64_t>(v);
    std::string b(8, '\0');
    for (int i = 7; i >= 0; --i) {
      b[i] = static_cast<char>(u & 0xff);
      u >>= 8;
    }
    return {Type::kInt, std::move(b)};
  }
  static Param Uint(std::uint64_t v) { return Int(static_cast<std::int64_t>(v)); }
  static Param Null() { return {Type::kNull, {}}; }
};

using ResultPtr = std::unique_ptr<PGresult, decltype(&PQclear)>;

// Reading a binary result.
std::int64_t Int(const PGresult* r, int row, int col) {
  const unsigned char* p = reinterpret_cast<const unsigned char*>(PQgetvalue(r, row, col));
  const int n = PQgetlength(r, row, col);
  std::uint64_t u = 0;
  for (int i = 0; i < n; ++i) u = (u << 8) | p[i];
  if (n == 4) return static_cast<std::int32_t>(u);  // int4 (COUNT is int8, length() int4)
  return static_cast<std::int64_t>(u);
}
std::uint64_t Uint(const PGresult* r, int row, int col) {
  return static_cast<std::uint64_t>(Int(r, row, col));
}
std::string Bytes(const PGresult* r, int row, int col) {
  return std::string(PQgetvalue(r, row, col), static_cast<std::size_t>(PQgetlength(r, row, col)));
}
bool IsNull(const PGresult* r, int row, int col) { return PQgetisnull(r, row, col) != 0; }

// One connection to the database with its prepared statements. The store
// has two: one for documents, one for leases, so that a long load or commit
// never holds a renewal back. Not thread-safe: each is used under its own
// mutex.
class Session {
 public:
  Session(PGconn* conn, std::int64_t lease_ms) : conn_(conn), lease_ms_(lease_ms) {}
  ~Session() { PQfinish(conn_); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // An error of the connection or of a statement, with PostgreSQL's words.
  Status Error(const std::string& what, const PGresult* r) const {
    std::string msg = r ? PQresultErrorMessage(r) : PQerrorMessage(conn_);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    if (PQstatus(conn_) != CONNECTION_OK)
      return Status::Unavailable(what + ": the database connection is lost (" + msg + ")");
    const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
    // Class 53: insufficient resources (disk full, out of memory).
    if (state && std::strncmp(state, "53", 2) == 0)
      return Status::ResourceExhausted(what + ": " + msg);
    return Status::Internal(what + ": " + msg);
  }

  // A connection lost between transactions (the database restarted, a
  // network cut) is opened again, with its statements; one lost inside a
  // transaction fails that transaction. (Leases live in the database, not in
  // the session: they survive a reconnect.)
  Status EnsureConnected() {
    if (PQstatus(conn_) == CONNECTION_OK) return Status::Ok();
    if (PQtransactionStatus(conn_) == PQTRANS_INTRANS ||
        PQtransactionStatus(conn_) == PQTRANS_INERROR)
      return Error("the store", nullptr);
    PQreset(conn_);
    if (PQstatus(conn_) != CONNECTION_OK) return Error("reconnecting to the database", nullptr);
    prepared_.clear();
    SKL_RETURN_IF_ERROR(SessionSettings());
    Log(LogLevel::kWarning, "reconnected to the database", {});
    return Status::Ok();
  }

  // Every session: no notices; and a transaction left open (this process
  // paused or cut off in the middle of a commit) ends after half a lease, so
  // that its lock on a lease row cannot hold a takeover back. Its commit then
  // fails, unacknowledged, and changes nothing.
  Status SessionSettings() {
    ResultPtr r(PQexec(conn_, ("SET client_min_messages = warning; "
                               "SET idle_in_transaction_session_timeout = " +
                               std::to_string(std::max<std::int64_t>(lease_ms_ / 2, 50)))
                                  .c_str()),
                &PQclear);
    if (PQresultStatus(r.get()) != PGRES_COMMAND_OK) return Error("the store", r.get());
    return Status::Ok();
  }

  // Runs a statement without parameters (several may be given at once).
  Status Exec(const std::string& sql) {
    SKL_RETURN_IF_ERROR(EnsureConnected());
    ResultPtr r(PQexec(conn_, sql.c_str()), &PQclear);
    ExecStatusType st = PQresultStatus(r.get());
    if (st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK) return Status::Ok();
    return Error("the store", r.get());
  }

  // Runs a prepared statement (prepared on first use) with binary parameters
  // and results.
  StatusOr<ResultPtr> Query(const char* sql, const std::vector<Param>& params) {
    SKL_RETURN_IF_ERROR(EnsureConnected());
    auto it = prepared_.find(sql);
    if (it == prepared_.end()) {
      // The parameters' types from this first call (NULL: from the context).
      std::vector<Oid> types(params.size(), 0);
      for (std::size_t i = 0; i < params.size(); ++i)
        types[i] = params[i].type == Param::Type::kText    ? 25    // text
                   : params[i].type == Param::Type::kBytes ? 17    // bytea
                   : params[i].type == Param::Type::kInt   ? 20    // int8
                                                           : 0;
      std::string name = "s" + std::to_string(prepared_.size());
      ResultPtr p(PQprepare(conn_, name.c_str(), sql, static_cast<int>(types.size()),
                            types.data()),
                  &PQclear);
      if (PQresultStatus(p.get()) != PGRES_COMMAND_OK) return Error("preparing a statement", p.get());
      it = prepared_.emplace(sql, std::move(name)).first;
    }
    std::vector<const char*> values(params.size());
    std::vector<int> lengths(params.size()), formats(params.size(), 1);
    for (std::size_t i = 0; i < params.size(); ++i) {
      values[i] = params[i].type == Param::Type::kNull ? nullptr : params[i].bytes.data();
      lengths[i] = static_cast<int>(params[i].bytes.size());
    }
    ResultPtr r(PQexecPrepared(conn_, it->second.c_str(), static_cast<int>(params.size()),
                               values.data(), lengths.data(), formats.data(), 1),
                &PQclear);
    ExecStatusType st = PQresultStatus(r.get());
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) return Error("the store", r.get());
    return r;
  }
  Status Run(const char* sql, const std::vector<Param>& params) {
    SKL_ASSIGN_OR_RETURN(ResultPtr r, Query(sql, params));
    return Status::Ok();
  }

 private:
  PGconn* conn_;
  std::int64_t lease_ms_;
  std::map<std::string, std::string> prepared_;  // SQL -> statement name
};

class PostgresStore final : public Store {
 public:
  PostgresStore(PGconn* conn, PGconn* lease_conn, const PostgresOptions& options)
      : options_(Normalized(options)),
        main_(conn, options_.lease_ms),
        leases_(lease_conn, options_.lease_ms) {}

  // The schema: created in an empty database, upgraded in place from an older
  // version, a newer one refused before anything changes.
  Status Init() {
    SKL_RETURN_IF_ERROR(main_.SessionSettings());
    SKL_RETURN_IF_ERROR(leases_.SessionSettings());
    // Servers starting together on one database: one at a time reads and
    // writes the schema (a lock held until this transaction ends).
    return InTransaction([&]() -> Status {
      SKL_RETURN_IF_ERROR(Run("SELECT pg_advisory_xact_lock($1)", {Param::Int(kSchemaLock)}));
      int version = 0;
      SKL_ASSIGN_OR_RETURN(ResultPtr has, Query("SELECT to_regclass('meta') IS NOT NULL", {}));
      if (PQgetvalue(has.get(), 0, 0)[0] != 0) {
        SKL_ASSIGN_OR_RETURN(ResultPtr v,
                             Query("SELECT value FROM meta WHERE key='schema_version'", {}));
        if (PQntuples(v.get()) == 1) {
          version = std::atoi(Bytes(v.get(), 0, 0).c_str());
          if (version < 1)
            return Status(StatusCode::kDataLoss, "the store has a bad schema version");
        }
      }
      if (version > kSchemaVersion)
        return Status::FailedPrecondition(
            "the store was written by a newer SkeletonLab (schema " + std::to_string(version) +
            ", this server knows " + std::to_string(kSchemaVersion) + "); refusing to open it");
      if (version == kSchemaVersion) return Status::Ok();
      if (version > 0) {
        for (const Migration& m : kMigrations) {
          if (m.to <= version || m.sql[0] == '\0') continue;
          if (Status step = Exec(m.sql); !step.ok())
            return Status(step.code(), "upgrading the store to schema " + std::to_string(m.to) +
                                           ": " + step.message());
        }
      }
      SKL_RETURN_IF_ERROR(Exec(kSchema));
      SKL_RETURN_IF_ERROR(Run("INSERT INTO meta(key,value) VALUES('schema_version',$1) "
                              "ON CONFLICT(key) DO UPDATE SET value=EXCLUDED.value",
                              {Param::Text(std::to_string(kSchemaVersion))}));
      if (version != 0) upgraded_from_ = version;
      return Status::Ok();
    });
  }
  int upgraded_from() const { return upgraded_from_; }

  Status CreateDocument(const DocumentRow& row, const RevisionRow& first,
                        const std::string& snapshot) override {
    std::lock_guard lock(mu_);
    return InTransaction([&]() -> Status {
      std::vector<Param> p = {Param::Text(row.id),          Param::Text(row.name),
                              Param::Text(row.owner),       Param::Int(row.create_time_ms),
                              Param::Int(row.update_time_ms), Param::Uint(row.revision),
                              Param::Text(row.mesh),        Param::Uint(row.nodes)};
      AddCounts(row.revision, row.counts, &p);
      SKL_RETURN_IF_ERROR(Run("INSERT INTO documents(" SKL_DOCUMENT_COLUMNS
                              ") VALUES($1,$2,$3,$4,$5,$6,$7,$8,$9,$10,$11,$12,$13,$14,$15,"
                              "$16,$17,$18)",
                              p));
      SKL_RETURN_IF_ERROR(InsertRevision(row.id, first));
      SKL_RETURN_IF_ERROR(InsertSnapshot(row.id, row.revision, snapshot));
      // Its creator holds it from the start.
      SKL_RETURN_IF_ERROR(Run("INSERT INTO leases(doc,holder,address,epoch,expires) "
                              "VALUES($1,$2,$3,1," SKL_NOW_MS " + $4)",
                              {Param::Text(row.id), Param::Text(options_.instance),
                               Param::Text(options_.address), Param::Int(options_.lease_ms)}));
      SetHeld(row.id, 1);
      return Status::Ok();
    });
  }

  bool shared() const override { return true; }
  void SetAdvertisedAddress(const std::string& address) override {
    std::scoped_lock lock(mu_, lease_mu_);
    options_.address = address;
  }
  std::int64_t lease_ms() const override { return options_.lease_ms; }

  StatusOr<Lease> AcquireLease(const std::string& doc) override {
    std::lock_guard lock(lease_mu_);
    // Taken when nobody holds it, it expired, this instance holds it, or the
    // holder named this instance's address (gone: this one listens there).
    // The epoch rises whenever it passes to another instance.
    SKL_ASSIGN_OR_RETURN(
        ResultPtr taken,
        leases_.Query("INSERT INTO leases(doc,holder,address,epoch,expires) "
              "SELECT $1,$2,$3,1," SKL_NOW_MS " + $4 WHERE EXISTS(SELECT 1 FROM documents "
              "WHERE id=$1) ON CONFLICT(doc) DO UPDATE SET holder=EXCLUDED.holder, "
              "address=EXCLUDED.address, epoch=CASE WHEN leases.holder=EXCLUDED.holder THEN "
              "leases.epoch ELSE leases.epoch+1 END, expires=EXCLUDED.expires "
              "WHERE leases.holder=EXCLUDED.holder OR leases.expires<=" SKL_NOW_MS
              " OR (leases.address=EXCLUDED.address AND leases.address<>'') "
              "RETURNING epoch, expires - " SKL_NOW_MS,
              {Param::Text(doc), Param::Text(options_.instance), Param::Text(options_.address),
               Param::Int(options_.lease_ms)}));
    Lease l;
    if (PQntuples(taken.get()) == 1) {
      l.holder = options_.instance;
      l.address = options_.address;
      l.epoch = Uint(taken.get(), 0, 0);
      l.remaining_ms = Int(taken.get(), 0, 1);
      l.mine = true;
      // (A new epoch for a document held before: someone held it in between;
      // the registry compares epochs and reloads.)
      SetHeld(doc, l.epoch);
      return l;
    }
    SKL_ASSIGN_OR_RETURN(ResultPtr other,
                         leases_.Query("SELECT holder, address, epoch, expires - " SKL_NOW_MS
                               " FROM leases WHERE doc=$1",
                               {Param::Text(doc)}));
    if (PQntuples(other.get()) == 0) return Status::NotFound("no document " + doc);
    l.holder = Bytes(other.get(), 0, 0);
    l.address = Bytes(other.get(), 0, 1);
    l.epoch = Uint(other.get(), 0, 2);
    l.remaining_ms = Int(other.get(), 0, 3);
    if (std::optional<std::uint64_t> was = HeldEpoch(doc)) MarkLost(doc, *was);
    return l;
  }

  StatusOr<std::vector<std::string>> RenewLeases() override {
    std::lock_guard lock(lease_mu_);
    std::map<std::string, std::uint64_t> held;
    std::vector<std::string> lost;
    {
      std::lock_guard h(held_mu_);
      lost.assign(lost_.begin(), lost_.end());
      lost_.clear();
      held = held_;
    }
    if (held.empty()) return lost;
    // On the lease connection: a long load or commit on the other one never
    // holds a renewal back.
    SKL_ASSIGN_OR_RETURN(ResultPtr r, leases_.Query("UPDATE leases SET expires=" SKL_NOW_MS
                                                    " + $2 WHERE holder=$1 RETURNING doc, epoch",
                                                    {Param::Text(options_.instance),
                                                     Param::Int(options_.lease_ms)}));
    std::map<std::string, std::uint64_t> renewed;
    for (int i = 0; i < PQntuples(r.get()); ++i)
      renewed.emplace(Bytes(r.get(), i, 0), Uint(r.get(), i, 1));
    for (const auto& [doc, epoch] : held) {
      auto found = renewed.find(doc);
      if (found != renewed.end() && found->second == epoch) continue;
      std::lock_guard h(held_mu_);
      auto it = held_.find(doc);
      if (it == held_.end() || it->second != epoch) continue;  // changed meanwhile
      held_.erase(it);
      lost.push_back(doc);
    }
    return lost;
  }

  bool Holds(const std::string& doc) override { return HeldEpoch(doc).has_value(); }

  Status ReleaseLease(const std::string& doc) override {
    std::lock_guard lock(lease_mu_);
    {
      std::lock_guard h(held_mu_);
      if (held_.erase(doc) == 0) return Status::Ok();
    }
    return leases_.Run(
        "UPDATE leases SET holder='', address='', expires=0 WHERE doc=$1 AND holder=$2",
        {Param::Text(doc), Param::Text(options_.instance)});
  }

  StatusOr<std::vector<DocumentRow>> ListDocuments() override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r,
                         Query("SELECT " SKL_DOCUMENT_COLUMNS " FROM documents ORDER BY id", {}));
    std::vector<DocumentRow> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) out.push_back(ReadDoc(r.get(), i));
    return out;
  }

  StatusOr<LoadedDocument> LoadDocument(const std::string& id) override {
    std::lock_guard lock(mu_);
    LoadedDocument out;
    {
      SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT " SKL_DOCUMENT_COLUMNS
                                              " FROM documents WHERE id=$1",
                                              {Param::Text(id)}));
      if (PQntuples(r.get()) == 0) return Status::NotFound("no document " + id);
      out.row = ReadDoc(r.get(), 0);
    }
    {
      // The row's revision may lag (most commits leave it): the latest stored
      // revision is the document's.
      SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT revision, time FROM revisions WHERE doc=$1 "
                                              "ORDER BY revision DESC LIMIT 1",
                                              {Param::Text(id)}));
      if (PQntuples(r.get()) == 1 && Uint(r.get(), 0, 0) > out.row.revision) {
        out.row.revision = Uint(r.get(), 0, 0);
        out.row.update_time_ms = std::max(out.row.update_time_ms, Int(r.get(), 0, 1));
        out.row.counts.reset();  // of an older revision
      }
    }
    {
      SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT revision, skeleton FROM snapshots WHERE "
                                              "doc=$1 ORDER BY revision DESC LIMIT 1",
                                              {Param::Text(id)}));
      if (PQntuples(r.get()) == 1) {
        out.snapshot_revision = Uint(r.get(), 0, 0);
        out.snapshot = Bytes(r.get(), 0, 1);
      }
    }
    SKL_ASSIGN_OR_RETURN(out.revisions,
                         RevisionsLocked(id, out.snapshot_revision + 1, out.row.revision));
    {
      SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT usr, stack, seq, step FROM stacks WHERE "
                                              "doc=$1 ORDER BY usr, stack, seq",
                                              {Param::Text(id)}));
      for (int i = 0; i < PQntuples(r.get()); ++i) {
        std::string user = Bytes(r.get(), i, 0);
        int stack = static_cast<int>(Int(r.get(), i, 1));
        if (out.stacks.empty() || out.stacks.back().user != user ||
            out.stacks.back().stack != stack)
          out.stacks.push_back({user, stack, {}});
        out.stacks.back().steps.emplace_back(Uint(r.get(), i, 2), Bytes(r.get(), i, 3));
      }
    }
    SKL_RETURN_IF_ERROR(Pairs("SELECT usr, state FROM selections WHERE doc=$1 ORDER BY usr", id,
                              &out.selections));
    SKL_RETURN_IF_ERROR(
        Pairs("SELECT id, data FROM comments WHERE doc=$1 ORDER BY id", id, &out.comments));
    SKL_RETURN_IF_ERROR(
        Pairs("SELECT usr, role FROM shares WHERE doc=$1 ORDER BY usr", id, &out.shares));
    SKL_RETURN_IF_ERROR(
        Pairs("SELECT usr, marks FROM reviews WHERE doc=$1 ORDER BY usr", id, &out.reviews));
    return out;
  }

  Status RenameDocument(const std::string& id, const std::string& name,
                        std::int64_t time_ms, std::uint64_t epoch) override {
    std::lock_guard lock(mu_);
    return FencedLocked(id, epoch, [&] {
      return Run("UPDATE documents SET name=$1, update_time=$2 WHERE id=$3",
                 {Param::Text(name), Param::Int(time_ms), Param::Text(id)});
    });
  }

  Status SetDocumentMesh(const std::string& id, const std::string& mesh,
                         std::uint64_t epoch) override {
    std::lock_guard lock(mu_);
    return FencedLocked(id, epoch, [&] {
      return Run("UPDATE documents SET mesh=$1 WHERE id=$2", {Param::Text(mesh), Param::Text(id)});
    });
  }

  Status DeleteDocument(const std::string& id, std::uint64_t epoch) override {
    std::lock_guard lock(mu_);
    return InTransaction([&]() -> Status {
      SKL_RETURN_IF_ERROR(FenceLocked(id, epoch));
      SKL_RETURN_IF_ERROR(Run("DELETE FROM documents WHERE id=$1", {Param::Text(id)}));
      for (const char* sql :
           {"DELETE FROM revisions WHERE doc=$1", "DELETE FROM snapshots WHERE doc=$1",
            "DELETE FROM stacks WHERE doc=$1", "DELETE FROM selections WHERE doc=$1",
            "DELETE FROM comments WHERE doc=$1", "DELETE FROM shares WHERE doc=$1",
            "DELETE FROM requests WHERE doc=$1", "DELETE FROM reviews WHERE doc=$1",
            "DELETE FROM annotations WHERE doc=$1", "DELETE FROM leases WHERE doc=$1"})
        SKL_RETURN_IF_ERROR(Run(sql, {Param::Text(id)}));
      std::lock_guard h(held_mu_);
      held_.erase(id);
      return Status::Ok();
    });
  }

  Status Commit(const CommitRecord& r) override {
    return group_.Commit(r, [this](const std::vector<const CommitRecord*>& group,
                                   std::vector<Status>* out) {
      std::lock_guard lock(mu_);
      WriteInOneTransaction(
          group, "BEGIN", [this](const std::string& sql) { return Exec(sql); },
          [this](const CommitRecord& one) { return CommitLocked(one); }, out);
    });
  }

  Status UpdateDocumentRow(const std::string& id, std::uint64_t revision,
                           std::int64_t update_time_ms, std::uint64_t nodes,
                           const std::optional<DocumentCounts>& counts,
                           std::uint64_t epoch) override {
    std::lock_guard lock(mu_);
    return FencedLocked(id, epoch, [&] { return UpdateRowLocked(id, revision, update_time_ms, nodes, counts); });
  }

  StatusOr<std::vector<std::string>> DocumentsBehindTheirRevisions() override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(
        ResultPtr r,
        Query("SELECT d.id FROM documents d WHERE d.counts_revision IS NULL OR "
              "d.counts_revision <> d.revision OR d.revision < "
              "(SELECT MAX(r.revision) FROM revisions r WHERE r.doc = d.id) ORDER BY d.id",
              {}));
    std::vector<std::string> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) out.push_back(Bytes(r.get(), i, 0));
    return out;
  }

  StatusOr<std::vector<RevisionRow>> Revisions(const std::string& doc, std::uint64_t from,
                                               std::uint64_t to) override {
    std::lock_guard lock(mu_);
    return RevisionsLocked(doc, from, to);
  }

  StatusOr<std::pair<std::uint64_t, std::string>> SnapshotAtOrBefore(
      const std::string& doc, std::uint64_t revision) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT revision, skeleton FROM snapshots WHERE "
                                            "doc=$1 AND revision<=$2 ORDER BY revision DESC "
                                            "LIMIT 1",
                                            {Param::Text(doc), Param::Uint(revision)}));
    if (PQntuples(r.get()) == 0) return Status::NotFound("no snapshot of " + doc);
    return std::pair<std::uint64_t, std::string>(Uint(r.get(), 0, 0), Bytes(r.get(), 0, 1));
  }

  StatusOr<std::string> LoadStep(const std::string& doc, const std::string& user, int stack,
                                 std::uint64_t seq) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r,
                         Query("SELECT step FROM stacks WHERE doc=$1 AND usr=$2 AND stack=$3 "
                               "AND seq=$4",
                               {Param::Text(doc), Param::Text(user), Param::Int(stack),
                                Param::Uint(seq)}));
    if (PQntuples(r.get()) == 0)
      return Status::NotFound("no stored step " + std::to_string(seq) + " of " + user);
    return Bytes(r.get(), 0, 0);
  }

  StatusOr<std::optional<std::string>> FindRequest(const std::string& doc,
                                                   const std::string& user,
                                                   const std::string& request_id) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT response FROM requests WHERE doc=$1 AND "
                                            "usr=$2 AND request_id=$3",
                                            {Param::Text(doc), Param::Text(user),
                                             Param::Text(request_id)}));
    std::optional<std::string> out;
    if (PQntuples(r.get()) == 1) out = Bytes(r.get(), 0, 0);
    return out;
  }

  Status PutSelection(const std::string& doc, const std::string& user,
                      const std::string& blob, std::uint64_t epoch) override {
    std::lock_guard lock(mu_);
    return FencedLocked(doc, epoch, [&] { return PutSelectionLocked(doc, user, blob); });
  }

  Status PutAnnotations(const std::string& doc,
                        const std::vector<AnnotationRow>& rows,
                        std::uint64_t epoch) override {
    if (rows.empty()) return Status::Ok();
    std::lock_guard lock(mu_);
    return InTransaction([&]() -> Status {
      SKL_RETURN_IF_ERROR(FenceLocked(doc, epoch));
      for (const AnnotationRow& a : rows) SKL_RETURN_IF_ERROR(PutAnnotationLocked(doc, a));
      return Status::Ok();
    });
  }

  StatusOr<std::vector<AnnotationRow>> ListedAnnotations(const std::string& doc,
                                                         std::uint64_t revision,
                                                         std::uint64_t seq,
                                                         std::size_t limit) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(
        ResultPtr r,
        Query("SELECT seq,revision,time,usr,kind,key,op,summary,nodes FROM annotations "
              "WHERE doc=$1 AND op<>'' AND (revision<$2 OR (revision=$2 AND ($3=0 OR seq<=$3))) "
              "ORDER BY revision DESC, seq DESC LIMIT $4",
              {Param::Text(doc), Param::Uint(revision), Param::Uint(seq), Param::Uint(limit)}));
    std::vector<AnnotationRow> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) {
      AnnotationRow a;
      a.seq = Uint(r.get(), i, 0);
      a.revision = Uint(r.get(), i, 1);
      a.time_ms = Int(r.get(), i, 2);
      a.user = Bytes(r.get(), i, 3);
      a.kind = static_cast<AnnotationRow::Kind>(Int(r.get(), i, 4));
      a.key = Bytes(r.get(), i, 5);
      a.op = Bytes(r.get(), i, 6);
      a.summary = Bytes(r.get(), i, 7);
      a.nodes = Uint(r.get(), i, 8);
      out.push_back(std::move(a));
    }
    return out;
  }

  StatusOr<std::vector<AnnotationRow>> AnnotationsAt(const std::string& doc,
                                                     AnnotationRow::Kind kind,
                                                     std::uint64_t revision) override {
    std::lock_guard lock(mu_);
    // The last change per key at or before the revision (seq grows with time).
    SKL_ASSIGN_OR_RETURN(
        ResultPtr r,
        Query("SELECT a.seq,a.revision,a.time,a.usr,a.key,a.state FROM annotations a "
              "JOIN (SELECT key, MAX(seq) AS last FROM annotations "
              "WHERE doc=$1 AND kind=$2 AND revision<=$3 GROUP BY key) l ON a.seq = l.last "
              "WHERE length(a.state) > 0 ORDER BY a.key",
              {Param::Text(doc), Param::Int(static_cast<std::int64_t>(kind)),
               Param::Uint(revision)}));
    std::vector<AnnotationRow> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) {
      AnnotationRow a;
      a.kind = kind;
      a.seq = Uint(r.get(), i, 0);
      a.revision = Uint(r.get(), i, 1);
      a.time_ms = Int(r.get(), i, 2);
      a.user = Bytes(r.get(), i, 3);
      a.key = Bytes(r.get(), i, 4);
      a.state = Bytes(r.get(), i, 5);
      out.push_back(std::move(a));
    }
    return out;
  }

  Status PutShare(const std::string& doc, const std::string& user,
                  const std::string& role, std::uint64_t epoch) override {
    std::lock_guard lock(mu_);
    return FencedLocked(doc, epoch, [&] {
      if (role.empty())
        return Run("DELETE FROM shares WHERE doc=$1 AND usr=$2",
                   {Param::Text(doc), Param::Text(user)});
      return Run("INSERT INTO shares(doc,usr,role) VALUES($1,$2,$3) "
                 "ON CONFLICT(doc,usr) DO UPDATE SET role=EXCLUDED.role",
                 {Param::Text(doc), Param::Text(user), Param::Text(role)});
    });
  }

  StatusOr<std::vector<std::pair<std::string, std::string>>> SharesOf(
      const std::string& user) override {
    std::lock_guard lock(mu_);
    std::vector<std::pair<std::string, std::string>> out;
    SKL_RETURN_IF_ERROR(
        Pairs("SELECT doc, role FROM shares WHERE usr=$1 ORDER BY doc", user, &out));
    return out;
  }

  Status PutClipboard(const std::string& user, const std::string& blob) override {
    std::lock_guard lock(mu_);
    return Run("INSERT INTO clipboards(usr,data) VALUES($1,$2) "
               "ON CONFLICT(usr) DO UPDATE SET data=EXCLUDED.data",
               {Param::Text(user), Param::Bytes(blob)});
  }

  StatusOr<std::optional<std::string>> GetClipboard(const std::string& user) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r,
                         Query("SELECT data FROM clipboards WHERE usr=$1", {Param::Text(user)}));
    std::optional<std::string> out;
    if (PQntuples(r.get()) == 1) out = Bytes(r.get(), 0, 0);
    return out;
  }

  Status PutMesh(const MeshRow& m) override {
    std::lock_guard lock(mu_);
    return Run("INSERT INTO meshes(id,name,info,data) VALUES($1,$2,$3,$4) "
               "ON CONFLICT(id) DO NOTHING",
               {Param::Text(m.id), Param::Text(m.name), Param::Bytes(m.info),
                Param::Bytes(m.data)});
  }

  StatusOr<MeshRow> GetMesh(const std::string& id, bool with_data) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r,
                         Query(with_data ? "SELECT id,name,info,data FROM meshes WHERE id=$1"
                                         : "SELECT id,name,info,''::bytea FROM meshes WHERE id=$1",
                               {Param::Text(id)}));
    if (PQntuples(r.get()) == 0) return Status::NotFound("no mesh " + id);
    MeshRow m;
    m.id = Bytes(r.get(), 0, 0);
    m.name = Bytes(r.get(), 0, 1);
    m.info = Bytes(r.get(), 0, 2);
    m.data = Bytes(r.get(), 0, 3);
    return m;
  }

  Status AddMeshUser(const std::string& mesh, const std::string& user) override {
    std::lock_guard lock(mu_);
    return Run("INSERT INTO mesh_users(mesh,usr) VALUES($1,$2) ON CONFLICT DO NOTHING",
               {Param::Text(mesh), Param::Text(user)});
  }

  StatusOr<bool> IsMeshUser(const std::string& mesh, const std::string& user) override {
    std::lock_guard lock(mu_);
    SKL_ASSIGN_OR_RETURN(ResultPtr r, Query("SELECT 1 FROM mesh_users WHERE mesh=$1 AND usr=$2",
                                            {Param::Text(mesh), Param::Text(user)}));
    return PQntuples(r.get()) == 1;
  }

 private:
  Status Exec(const std::string& sql) { return main_.Exec(sql); }
  StatusOr<ResultPtr> Query(const char* sql, const std::vector<Param>& params) {
    return main_.Query(sql, params);
  }
  Status Run(const char* sql, const std::vector<Param>& params) { return main_.Run(sql, params); }

  // Runs `body` in a transaction: committed when it succeeds, rolled back
  // when not.
  template <typename F>
  Status InTransaction(F body) {
    SKL_RETURN_IF_ERROR(Exec("BEGIN"));
    Status st = body();
    if (!st.ok()) {
      Exec("ROLLBACK").ok();
      return st;
    }
    if (Status end = Exec("COMMIT"); !end.ok()) {
      Exec("ROLLBACK").ok();
      return end;
    }
    return Status::Ok();
  }

  Status Pairs(const char* sql, const std::string& id,
               std::vector<std::pair<std::string, std::string>>* out) {
    SKL_ASSIGN_OR_RETURN(ResultPtr r, Query(sql, {Param::Text(id)}));
    for (int i = 0; i < PQntuples(r.get()); ++i)
      out->emplace_back(Bytes(r.get(), i, 0), Bytes(r.get(), i, 1));
    return Status::Ok();
  }

  static DocumentRow ReadDoc(const PGresult* r, int i) {
    DocumentRow d;
    d.id = Bytes(r, i, 0);
    d.name = Bytes(r, i, 1);
    d.owner = Bytes(r, i, 2);
    d.create_time_ms = Int(r, i, 3);
    d.update_time_ms = Int(r, i, 4);
    d.revision = Uint(r, i, 5);
    d.mesh = Bytes(r, i, 6);
    d.nodes = Uint(r, i, 7);
    // Counts of another revision than the row's are not its counts.
    if (!IsNull(r, i, 17) && Uint(r, i, 17) == d.revision) {
      DocumentCounts c;
      c.links = Uint(r, i, 8);
      c.components = Uint(r, i, 9);
      c.loops = Uint(r, i, 10);
      c.branches = Uint(r, i, 11);
      c.leaf = Uint(r, i, 12);
      c.joint = Uint(r, i, 13);
      c.branching = Uint(r, i, 14);
      c.articulation = Uint(r, i, 15);
      c.isolated = Uint(r, i, 16);
      d.counts = c;
    }
    return d;
  }

  // The columns links .. counts_revision: `counts` as of `revision`, or none.
  static void AddCounts(std::uint64_t revision, const std::optional<DocumentCounts>& counts,
                        std::vector<Param>* p) {
    DocumentCounts c = counts.value_or(DocumentCounts{});
    for (std::uint64_t v : {c.links, c.components, c.loops, c.branches, c.leaf, c.joint,
                            c.branching, c.articulation, c.isolated})
      p->push_back(Param::Uint(v));
    p->push_back(counts ? Param::Uint(revision) : Param::Null());
  }

  Status UpdateRowLocked(const std::string& id, std::uint64_t revision,
                         std::int64_t update_time_ms, std::uint64_t nodes,
                         const std::optional<DocumentCounts>& counts) {
    if (!counts)
      return Run("UPDATE documents SET revision=$1, update_time=GREATEST(update_time, $2), "
                 "nodes=$3 WHERE id=$4",
                 {Param::Uint(revision), Param::Int(update_time_ms), Param::Uint(nodes),
                  Param::Text(id)});
    std::vector<Param> p = {Param::Uint(revision), Param::Int(update_time_ms), Param::Uint(nodes)};
    AddCounts(revision, counts, &p);
    p.push_back(Param::Text(id));
    return Run("UPDATE documents SET revision=$1, update_time=GREATEST(update_time, $2), "
               "nodes=$3, links=$4, components=$5, loops=$6, branches=$7, leaf=$8, joint=$9, "
               "branching=$10, articulation=$11, isolated=$12, counts_revision=$13 WHERE id=$14",
               p);
  }

  Status InsertRevision(const std::string& doc, const RevisionRow& r) {
    return Run("INSERT INTO revisions(doc,revision,author,time,op,kind,summary,delta,"
               "of_revision) VALUES($1,$2,$3,$4,$5,$6,$7,$8,$9)",
               {Param::Text(doc), Param::Uint(r.revision), Param::Text(r.author),
                Param::Int(r.time_ms), Param::Text(r.op), Param::Text(r.kind),
                Param::Text(r.summary), Param::Bytes(r.delta),
                r.of_revision ? Param::Uint(*r.of_revision) : Param::Null()});
  }

  Status InsertSnapshot(const std::string& doc, std::uint64_t revision, const std::string& blob) {
    return Run("INSERT INTO snapshots(doc,revision,skeleton) VALUES($1,$2,$3) "
               "ON CONFLICT(doc,revision) DO UPDATE SET skeleton=EXCLUDED.skeleton",
               {Param::Text(doc), Param::Uint(revision), Param::Bytes(blob)});
  }

  Status ApplyStack(const std::string& doc, const StackChange& c) {
    switch (c.kind) {
      case StackChange::Kind::kPut:
        return Run("INSERT INTO stacks(doc,usr,stack,seq,step) VALUES($1,$2,$3,$4,$5) "
                   "ON CONFLICT(doc,usr,stack,seq) DO UPDATE SET step=EXCLUDED.step",
                   {Param::Text(doc), Param::Text(c.user), Param::Int(c.stack),
                    Param::Uint(c.seq), Param::Bytes(c.step)});
      case StackChange::Kind::kDelete:
        return Run("DELETE FROM stacks WHERE doc=$1 AND usr=$2 AND stack=$3 AND seq=$4",
                   {Param::Text(doc), Param::Text(c.user), Param::Int(c.stack),
                    Param::Uint(c.seq)});
      case StackChange::Kind::kDeleteThrough:
        return Run("DELETE FROM stacks WHERE doc=$1 AND usr=$2 AND stack=$3 AND seq<=$4",
                   {Param::Text(doc), Param::Text(c.user), Param::Int(c.stack),
                    Param::Uint(c.seq)});
      case StackChange::Kind::kClear:
        return Run("DELETE FROM stacks WHERE doc=$1 AND usr=$2 AND stack=$3",
                   {Param::Text(doc), Param::Text(c.user), Param::Int(c.stack)});
    }
    return Status::Internal("bad stack change");
  }

  // Inside a transaction: whether this instance still holds the document's
  // lease with the epoch it took. The row stays locked (FOR SHARE) until the
  // transaction ends, so a takeover waits for this write and then raises the
  // epoch; a write after a takeover fails here (LEASE_LOST) and changes
  // nothing.
  Status FenceLocked(const std::string& doc, std::uint64_t epoch) {
    std::optional<std::uint64_t> held = HeldEpoch(doc);
    if (!held) return LeaseLost(doc);
    // A copy loaded under an older lease of this instance.
    if (epoch != 0 && epoch != *held) return LeaseLost(doc);
    SKL_ASSIGN_OR_RETURN(ResultPtr r,
                         Query("SELECT 1 FROM leases WHERE doc=$1 AND holder=$2 AND epoch=$3 "
                               "FOR SHARE",
                               {Param::Text(doc), Param::Text(options_.instance),
                                Param::Uint(*held)}));
    if (PQntuples(r.get()) == 1) return Status::Ok();
    MarkLost(doc, *held);
    return LeaseLost(doc);
  }

  // The leases held (held_mu_ only, never while waiting for the database).
  std::optional<std::uint64_t> HeldEpoch(const std::string& doc) {
    std::lock_guard h(held_mu_);
    auto it = held_.find(doc);
    if (it == held_.end()) return std::nullopt;
    return it->second;
  }
  void SetHeld(const std::string& doc, std::uint64_t epoch) {
    std::lock_guard h(held_mu_);
    held_[doc] = epoch;
  }
  // Lost, unless taken again meanwhile (another epoch).
  void MarkLost(const std::string& doc, std::uint64_t epoch) {
    std::lock_guard h(held_mu_);
    auto it = held_.find(doc);
    if (it == held_.end() || it->second != epoch) return;
    held_.erase(it);
    lost_.insert(doc);
  }
  // `write` in a transaction with the fence.
  template <typename F>
  Status FencedLocked(const std::string& doc, std::uint64_t epoch, F write) {
    return InTransaction([&]() -> Status {
      SKL_RETURN_IF_ERROR(FenceLocked(doc, epoch));
      return write();
    });
  }

  Status PutSelectionLocked(const std::string& doc, const std::string& user,
                            const std::string& blob) {
    return Run("INSERT INTO selections(doc,usr,state) VALUES($1,$2,$3) "
               "ON CONFLICT(doc,usr) DO UPDATE SET state=EXCLUDED.state",
               {Param::Text(doc), Param::Text(user), Param::Bytes(blob)});
  }

  // The annotation's current state (an empty one deletes its row) and its
  // journal entry.
  Status PutAnnotationLocked(const std::string& doc, const AnnotationRow& a) {
    const bool comment = a.kind == AnnotationRow::Kind::kComment;
    if (a.state.empty()) {
      SKL_RETURN_IF_ERROR(Run(comment ? "DELETE FROM comments WHERE doc=$1 AND id=$2"
                                      : "DELETE FROM reviews WHERE doc=$1 AND usr=$2",
                              {Param::Text(doc), Param::Text(a.key)}));
    } else {
      SKL_RETURN_IF_ERROR(
          Run(comment ? "INSERT INTO comments(doc,id,data) VALUES($1,$2,$3) "
                        "ON CONFLICT(doc,id) DO UPDATE SET data=EXCLUDED.data"
                      : "INSERT INTO reviews(doc,usr,marks) VALUES($1,$2,$3) "
                        "ON CONFLICT(doc,usr) DO UPDATE SET marks=EXCLUDED.marks",
              {Param::Text(doc), Param::Text(a.key), Param::Bytes(a.state)}));
    }
    return Run("INSERT INTO annotations(doc,revision,time,usr,kind,key,op,summary,nodes,state) "
               "VALUES($1,$2,$3,$4,$5,$6,$7,$8,$9,$10)",
               {Param::Text(doc), Param::Uint(a.revision), Param::Int(a.time_ms),
                Param::Text(a.user), Param::Int(static_cast<std::int64_t>(a.kind)),
                Param::Text(a.key), Param::Text(a.op), Param::Text(a.summary),
                Param::Uint(a.nodes), Param::Bytes(a.state)});
  }

  StatusOr<std::vector<RevisionRow>> RevisionsLocked(const std::string& doc, std::uint64_t from,
                                                     std::uint64_t to) {
    std::vector<RevisionRow> out;
    if (from > to) return out;
    SKL_ASSIGN_OR_RETURN(ResultPtr r,
                         Query("SELECT revision,author,time,op,kind,summary,delta,of_revision "
                               "FROM revisions WHERE doc=$1 AND revision>=$2 AND revision<=$3 "
                               "ORDER BY revision",
                               {Param::Text(doc), Param::Uint(from), Param::Uint(to)}));
    for (int i = 0; i < PQntuples(r.get()); ++i) {
      RevisionRow row;
      row.revision = Uint(r.get(), i, 0);
      row.author = Bytes(r.get(), i, 1);
      row.time_ms = Int(r.get(), i, 2);
      row.op = Bytes(r.get(), i, 3);
      row.kind = Bytes(r.get(), i, 4);
      row.summary = Bytes(r.get(), i, 5);
      row.delta = Bytes(r.get(), i, 6);
      if (!IsNull(r.get(), i, 7)) row.of_revision = Uint(r.get(), i, 7);
      out.push_back(std::move(row));
    }
    return out;
  }

  Status CommitLocked(const CommitRecord& r) {
    // The fence, the revision and (most commits on a shared store) the row's
    // revision in one statement, one round trip: the revision is inserted only
    // from the lease row this instance still holds, which stays locked until
    // the transaction ends, and the row follows only a revision inserted.
    std::optional<std::uint64_t> held = HeldEpoch(r.document);
    if (!held) return LeaseLost(r.document);
    if (r.lease_epoch != 0 && r.lease_epoch != *held) return LeaseLost(r.document);
    const RevisionRow& rev = r.revision;
    std::vector<Param> p = {Param::Text(r.document),  Param::Uint(rev.revision),
                            Param::Text(rev.author),  Param::Int(rev.time_ms),
                            Param::Text(rev.op),      Param::Text(rev.kind),
                            Param::Text(rev.summary), Param::Bytes(rev.delta),
                            rev.of_revision ? Param::Uint(*rev.of_revision) : Param::Null(),
                            Param::Text(options_.instance), Param::Uint(*held)};
#define SKL_FENCED_REVISION                                                                   \
  "INSERT INTO revisions(doc,revision,author,time,op,kind,summary,delta,of_revision) "      \
  "SELECT $1::text,$2::bigint,$3::text,$4::bigint,$5::text,$6::text,$7::text,$8::bytea,"    \
  "$9::bigint FROM (SELECT 1 FROM leases WHERE doc=$1 AND holder=$10 AND epoch=$11 FOR "    \
  "SHARE) fence"
    const bool row_here = r.write_row && !r.counts;
    if (row_here) {
      p.push_back(Param::Int(r.update_time_ms));
      p.push_back(Param::Uint(r.nodes));
    }
    SKL_ASSIGN_OR_RETURN(
        ResultPtr written,
        Query(row_here ? "WITH ins AS (" SKL_FENCED_REVISION " RETURNING 1) UPDATE documents SET "
                         "revision=$2::bigint, update_time=GREATEST(update_time, $12::bigint), "
                         "nodes=$13::bigint WHERE id=$1::text AND EXISTS(SELECT 1 FROM ins)"
                       : SKL_FENCED_REVISION,
              p));
#undef SKL_FENCED_REVISION
    if (std::atoi(PQcmdTuples(written.get())) != 1) {
      MarkLost(r.document, *held);
      return LeaseLost(r.document);
    }
    if (r.write_row && !row_here)
      SKL_RETURN_IF_ERROR(UpdateRowLocked(r.document, r.revision.revision, r.update_time_ms,
                                          r.nodes, r.counts));
    for (const StackChange& c : r.stack_changes) SKL_RETURN_IF_ERROR(ApplyStack(r.document, c));
    for (const auto& [user, blob] : r.selections)
      SKL_RETURN_IF_ERROR(PutSelectionLocked(r.document, user, blob));
    for (const AnnotationRow& a : r.annotations)
      SKL_RETURN_IF_ERROR(PutAnnotationLocked(r.document, a));
    if (!r.request_id.empty()) {
      SKL_RETURN_IF_ERROR(Run("INSERT INTO requests(doc,usr,request_id,revision,response) "
                              "VALUES($1,$2,$3,$4,$5) ON CONFLICT(doc,usr,request_id) DO UPDATE "
                              "SET revision=EXCLUDED.revision, response=EXCLUDED.response",
                              {Param::Text(r.document), Param::Text(r.request_user),
                               Param::Text(r.request_id), Param::Uint(r.revision.revision),
                               Param::Bytes(r.request_response)}));
      SKL_RETURN_IF_ERROR(Run("DELETE FROM requests WHERE doc=$1 AND revision < $2",
                              {Param::Text(r.document),
                               Param::Int(static_cast<std::int64_t>(r.revision.revision) -
                                          static_cast<std::int64_t>(kRequestsKept))}));
    }
    if (r.snapshot)
      SKL_RETURN_IF_ERROR(InsertSnapshot(r.document, r.snapshot_revision, *r.snapshot));
    return Status::Ok();
  }

  static PostgresOptions Normalized(PostgresOptions o) {
    if (o.instance.empty()) o.instance = RandomInstanceId();
    o.lease_ms = std::max<std::int64_t>(o.lease_ms, 100);
    return o;
  }

  PostgresOptions options_;
  std::mutex mu_;  // main_ and everything written through it
  Session main_;
  std::mutex lease_mu_;  // leases_
  Session leases_;
  // The leases this instance holds (document -> epoch), and the ones it lost
  // since RenewLeases last said so.
  std::mutex held_mu_;
  std::map<std::string, std::uint64_t> held_;
  std::set<std::string> lost_;
  int upgraded_from_ = 0;
  GroupCommit group_;
};

}  // namespace

bool IsPostgresUri(const std::string& uri) {
  return uri.rfind("postgresql://", 0) == 0 || uri.rfind("postgres://", 0) == 0;
}

std::string StoreUriForLog(const std::string& uri) {
  std::string out = uri;
  // user:password@host
  const std::size_t scheme = out.find("://");
  const std::size_t at = out.find('@', scheme == std::string::npos ? 0 : scheme + 3);
  if (scheme != std::string::npos && at != std::string::npos) {
    const std::size_t colon = out.find(':', scheme + 3);
    if (colon != std::string::npos && colon < at) out.replace(colon + 1, at - colon - 1, "***");
  }
  // password=... in the query
  for (std::size_t p = out.find("password="); p != std::string::npos;
       p = out.find("password=", p + 1)) {
    const std::size_t begin = p + 9;
    const std::size_t end = std::min(out.find('&', begin), out.size());
    out.replace(begin, end - begin, "***");
  }
  return out;
}

StatusOr<std::unique_ptr<Store>> OpenPostgresStore(const std::string& uri,
                                                   const PostgresOptions& options) {
  if (!IsPostgresUri(uri))
    return Status::InvalidArgument("a PostgreSQL store is named by a postgresql:// URI, not " +
                                   uri);
  // Two sessions: documents, and leases (renewed even while a long load or
  // commit runs on the first).
  PGconn* conns[2] = {nullptr, nullptr};
  for (PGconn*& conn : conns) {
    conn = PQconnectdb(uri.c_str());
    if (conn == nullptr || PQstatus(conn) != CONNECTION_OK) {
      std::string msg = conn ? PQerrorMessage(conn) : "out of memory";
      for (PGconn* c : conns)
        if (c) PQfinish(c);
      while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
      return Status::Unavailable("cannot reach the database: " + msg);
    }
    // Notices (a table that exists already) are not for the server's stderr.
    PQsetNoticeProcessor(conn, [](void*, const char*) {}, nullptr);
  }
  auto store = std::make_unique<PostgresStore>(conns[0], conns[1], options);
  SKL_RETURN_IF_ERROR(store->Init());
  if (store->upgraded_from() != 0)
    Log(LogLevel::kInfo, "store upgraded",
        {{"store", "postgresql"},
         {"from_schema", std::to_string(store->upgraded_from())},
         {"to_schema", std::to_string(kSchemaVersion)}});
  return std::unique_ptr<Store>(std::move(store));
}

}  // namespace skeletonlab::server
