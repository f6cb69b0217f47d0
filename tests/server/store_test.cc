// The embedded store: one server per data directory, refusal of corrupt and
// newer stores (never a reset), the upgrade of older ones in place, and the
// listing's counts in the document rows.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <fstream>
#include <optional>
#include <thread>
#include <vector>

#include "server_test_util.h"
#include "store/store.h"

namespace skeletonlab::testing {
namespace {

TEST(StoreTest, SecondServerOnTheSameDirectoryIsRefused) {
  TempDir dir;
  auto first = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  auto second = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(second.status().message().find("another skeletonlab-server"), std::string::npos);
}

TEST(StoreTest, GarbageStoreIsRefusedAndLeftAlone) {
  TempDir dir;
  std::string db = dir.path() + "/skeletonlab.db";
  {
    std::ofstream f(db, std::ios::binary);
    f << std::string(8192, 'x');
  }
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kDataLoss) << s.status().ToString();
  std::ifstream f(db, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(content, std::string(8192, 'x'));
}

TEST(StoreTest, NewerSchemaIsRefused) {
  TempDir dir;
  {
    auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
    ASSERT_TRUE(s.ok());
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() + "/skeletonlab.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value='99' WHERE key='schema_version'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find("newer"), std::string::npos);
}

// The schema of version 1, as that version created it (with one document).
constexpr char kSchemaV1[] = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE documents(
  id TEXT PRIMARY KEY, name TEXT NOT NULL, owner TEXT NOT NULL,
  create_time INTEGER NOT NULL, update_time INTEGER NOT NULL,
  revision INTEGER NOT NULL, mesh TEXT NOT NULL DEFAULT '', nodes INTEGER NOT NULL DEFAULT 0);
CREATE TABLE revisions(
  doc TEXT NOT NULL, revision INTEGER NOT NULL, author TEXT NOT NULL, time INTEGER NOT NULL,
  op TEXT NOT NULL, kind TEXT NOT NULL, summary TEXT NOT NULL, delta BLOB NOT NULL,
  PRIMARY KEY(doc, revision)) WITHOUT ROWID;
CREATE TABLE snapshots(
  doc TEXT NOT NULL, revision INTEGER NOT NULL, skeleton BLOB NOT NULL,
  PRIMARY KEY(doc, revision)) WITHOUT ROWID;
CREATE TABLE stacks(
  doc TEXT NOT NULL, user TEXT NOT NULL, stack INTEGER NOT NULL, seq INTEGER NOT NULL,
  step BLOB NOT NULL, PRIMARY KEY(doc, user, stack, seq)) WITHOUT ROWID;
CREATE TABLE selections(
  doc TEXT NOT NULL, user TEXT NOT NULL, state BLOB NOT NULL,
  PRIMARY KEY(doc, user)) WITHOUT ROWID;
CREATE TABLE comments(
  doc TEXT NOT NULL, id TEXT NOT NULL, data BLOB NOT NULL,
  PRIMARY KEY(doc, id)) WITHOUT ROWID;
CREATE TABLE shares(
  doc TEXT NOT NULL, user TEXT NOT NULL, role TEXT NOT NULL,
  PRIMARY KEY(doc, user)) WITHOUT ROWID;
CREATE TABLE requests(
  doc TEXT NOT NULL, user TEXT NOT NULL, request_id TEXT NOT NULL, revision INTEGER NOT NULL,
  response BLOB NOT NULL, PRIMARY KEY(doc, user, request_id)) WITHOUT ROWID;
CREATE TABLE clipboards(user TEXT PRIMARY KEY, data BLOB NOT NULL);
CREATE TABLE meshes(
  id TEXT PRIMARY KEY, name TEXT NOT NULL, info BLOB NOT NULL, data BLOB NOT NULL);
CREATE INDEX shares_by_user ON shares(user);
CREATE TABLE mesh_users(
  mesh TEXT NOT NULL, user TEXT NOT NULL, PRIMARY KEY(mesh, user)) WITHOUT ROWID;
INSERT INTO meta VALUES('schema_version', '1');
INSERT INTO documents VALUES('d1', 'old', 'alice', 1000, 2000, 2, '', 3);
INSERT INTO revisions VALUES('d1', 0, 'alice', 1000, 'create', 'create', '', x'');
INSERT INTO revisions VALUES('d1', 1, 'alice', 1500, 'move', 'edit', '', x'');
INSERT INTO revisions VALUES('d1', 2, 'alice', 2000, 'move', 'edit', '', x'');
INSERT INTO snapshots VALUES('d1', 0, x'');
)sql";

void Sql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  std::string message = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << message;
}

std::string SchemaVersion(const std::string& db_path) {
  sqlite3* db = nullptr;
  std::string version;
  if (sqlite3_open(db_path.c_str(), &db) == SQLITE_OK) {
    sqlite3_stmt* q = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT value FROM meta WHERE key='schema_version'", -1, &q,
                           nullptr) == SQLITE_OK &&
        sqlite3_step(q) == SQLITE_ROW)
      version = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    sqlite3_finalize(q);
  }
  sqlite3_close(db);
  return version;
}

server::DocumentCounts SomeCounts() {
  server::DocumentCounts c;
  c.links = 2;
  c.components = 1;
  c.loops = 0;
  c.branches = 1;
  c.leaf = 2;
  c.joint = 1;
  return c;
}

// A store of schema 1 is upgraded in place: its rows keep what they had, have
// no counts until the server writes them (so the document is named for
// repair), and report them once written; the upgraded store opens as it is.
TEST(StoreTest, SchemaOneIsUpgradedInPlaceAndItsRowsAwaitTheirCounts) {
  TempDir dir;
  std::string db = dir.path() + "/skeletonlab.db";
  Sql(db, kSchemaV1);
  {
    auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    auto rows = (*s)->ListDocuments();
    ASSERT_TRUE(rows.ok()) << rows.status().ToString();
    ASSERT_EQ(rows->size(), 1u);
    const server::DocumentRow& row = rows->front();
    EXPECT_EQ(row.id, "d1");
    EXPECT_EQ(row.name, "old");
    EXPECT_EQ(row.owner, "alice");
    EXPECT_EQ(row.revision, 2u);
    EXPECT_EQ(row.nodes, 3u);
    EXPECT_EQ(row.update_time_ms, 2000);
    EXPECT_FALSE(row.counts.has_value());
    auto behind = (*s)->DocumentsBehindTheirRevisions();
    ASSERT_TRUE(behind.ok());
    EXPECT_EQ(*behind, std::vector<std::string>{"d1"});
    // The repair writes the row with its counts.
    ASSERT_TRUE((*s)->UpdateDocumentRow("d1", 2, 2000, 3, SomeCounts()).ok());
    rows = (*s)->ListDocuments();
    ASSERT_TRUE(rows.ok());
    ASSERT_TRUE(rows->front().counts.has_value());
    EXPECT_EQ(*rows->front().counts, SomeCounts());
    behind = (*s)->DocumentsBehindTheirRevisions();
    ASSERT_TRUE(behind.ok());
    EXPECT_TRUE(behind->empty());
    auto loaded = (*s)->LoadDocument("d1");
    ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
    EXPECT_EQ(loaded->row.counts, SomeCounts());
    // Version 3: old revisions do not say what they undid; new ones do.
    auto revs = (*s)->Revisions("d1", 0, 2);
    ASSERT_TRUE(revs.ok());
    ASSERT_EQ(revs->size(), 3u);
    EXPECT_FALSE(revs->back().of_revision.has_value());
    server::CommitRecord undo;
    undo.document = "d1";
    undo.revision.revision = 3;
    undo.revision.kind = undo.revision.op = "undo";
    undo.revision.of_revision = 2;
    undo.nodes = 3;
    ASSERT_TRUE((*s)->Commit(undo).ok());
    revs = (*s)->Revisions("d1", 3, 3);
    ASSERT_TRUE(revs.ok());
    ASSERT_EQ(revs->size(), 1u);
    EXPECT_EQ(revs->front().of_revision, std::optional<std::uint64_t>(2));
    // Version 4: review marks, written alone and with a commit, gone with an
    // empty blob.
    EXPECT_TRUE(loaded->reviews.empty());
    using Kind = server::AnnotationRow::Kind;
    ASSERT_TRUE((*s)->PutAnnotations("d1", {{.kind = Kind::kReview, .key = "alice",
                                             .state = "marks-a", .revision = 3,
                                             .user = "alice", .op = "review"}})
                    .ok());
    server::CommitRecord staling;
    staling.document = "d1";
    staling.revision.revision = 4;
    staling.revision.kind = staling.revision.op = "edit";
    staling.nodes = 3;
    staling.annotations = {{.kind = Kind::kReview, .key = "bob", .state = "marks-b",
                            .revision = 4, .user = "carol"}};
    ASSERT_TRUE((*s)->Commit(staling).ok());
    loaded = (*s)->LoadDocument("d1");
    ASSERT_TRUE(loaded.ok());
    using Rows = std::vector<std::pair<std::string, std::string>>;
    EXPECT_EQ(loaded->reviews, (Rows{{"alice", "marks-a"}, {"bob", "marks-b"}}));
    ASSERT_TRUE((*s)->PutAnnotations("d1", {{.kind = Kind::kReview, .key = "alice",
                                             .revision = 4, .user = "alice",
                                             .op = "clear-review"}})
                    .ok());
    loaded = (*s)->LoadDocument("d1");
    ASSERT_TRUE(loaded.ok());
    EXPECT_EQ(loaded->reviews, (Rows{{"bob", "marks-b"}}));
    // Version 5: the journal keeps every state with its revision.
    auto at3 = (*s)->AnnotationsAt("d1", Kind::kReview, 3);
    ASSERT_TRUE(at3.ok());
    ASSERT_EQ(at3->size(), 1u);
    EXPECT_EQ(at3->front().key, "alice");
    EXPECT_EQ(at3->front().state, "marks-a");
    auto at4 = (*s)->AnnotationsAt("d1", Kind::kReview, 4);
    ASSERT_TRUE(at4.ok());
    ASSERT_EQ(at4->size(), 1u);
    EXPECT_EQ(at4->front().key, "bob");
    // Listed: only the changes with an op, newest first.
    auto listed = (*s)->ListedAnnotations("d1", 4, 0, 10);
    ASSERT_TRUE(listed.ok());
    ASSERT_EQ(listed->size(), 2u);
    EXPECT_EQ(listed->at(0).op, "clear-review");
    EXPECT_EQ(listed->at(1).op, "review");
    EXPECT_EQ(listed->at(1).revision, 3u);
  }
  EXPECT_EQ(SchemaVersion(db), "5");
  auto again = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  auto rows = (*again)->ListDocuments();
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->front().counts, SomeCounts());
}

// Counts are of one revision: a row written at a later revision without them
// (a commit, or LoadDocument finding later revisions) has none, and is named
// for repair until a write brings them.
// A store of schema 4 has comments and marks but no journal: the upgrade
// journals them as they are, at the document's revision, unlisted.
TEST(StoreTest, SchemaFourAnnotationsAreJournaledAtTheCurrentRevision) {
  TempDir dir;
  std::string db = dir.path() + "/skeletonlab.db";
  {
    auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    server::DocumentRow row;
    row.id = "d1";
    row.name = "old";
    row.owner = "alice";
    server::RevisionRow first;
    first.kind = first.op = "create";
    ASSERT_TRUE((*s)->CreateDocument(row, first, "").ok());
    ASSERT_TRUE((*s)->UpdateDocumentRow("d1", 7, 7000, 0, SomeCounts()).ok());
  }
  // What a server of version 4 left: rows, no journal.
  Sql(db, "DROP TABLE annotations; UPDATE meta SET value='4' WHERE key='schema_version';"
          "INSERT INTO comments(doc,id,data) VALUES('d1','c1',x'0a026331');"
          "INSERT INTO reviews(doc,user,marks) VALUES('d1','bob',x'0801');");
  {
    auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    using Kind = server::AnnotationRow::Kind;
    for (Kind kind : {Kind::kComment, Kind::kReview}) {
      auto now = (*s)->AnnotationsAt("d1", kind, 7);
      ASSERT_TRUE(now.ok()) << now.status().ToString();
      ASSERT_EQ(now->size(), 1u);
      EXPECT_EQ(now->front().key, kind == Kind::kComment ? "c1" : "bob");
      EXPECT_EQ(now->front().revision, 7u);
      auto before = (*s)->AnnotationsAt("d1", kind, 6);
      ASSERT_TRUE(before.ok());
      EXPECT_TRUE(before->empty());
    }
    auto listed = (*s)->ListedAnnotations("d1", 7, 0, 10);
    ASSERT_TRUE(listed.ok());
    EXPECT_TRUE(listed->empty());
    auto loaded = (*s)->LoadDocument("d1");
    ASSERT_TRUE(loaded.ok());
    EXPECT_EQ(loaded->comments.size(), 1u);
    EXPECT_EQ(loaded->reviews.size(), 1u);
  }
  EXPECT_EQ(SchemaVersion(db), "5");
}

TEST(StoreTest, CountsAreOfTheRowsRevision) {
  TempDir dir;
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  server::DocumentRow row;
  row.id = "d1";
  row.name = "new";
  row.owner = "alice";
  row.nodes = 3;
  row.counts = SomeCounts();
  server::RevisionRow first;
  first.kind = first.op = "create";
  ASSERT_TRUE((*s)->CreateDocument(row, first, "").ok());
  auto rows = (*s)->ListDocuments();
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->front().counts, SomeCounts());
  auto behind = (*s)->DocumentsBehindTheirRevisions();
  ASSERT_TRUE(behind.ok());
  EXPECT_TRUE(behind->empty());
  // A commit that leaves the row: the row lags, and LoadDocument (which reads
  // the latest revision) has no counts for it.
  server::CommitRecord c;
  c.document = "d1";
  c.revision.revision = 1;
  c.revision.kind = c.revision.op = "edit";
  c.nodes = 4;
  ASSERT_TRUE((*s)->Commit(c).ok());
  auto loaded = (*s)->LoadDocument("d1");
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->row.revision, 1u);
  EXPECT_FALSE(loaded->row.counts.has_value());
  behind = (*s)->DocumentsBehindTheirRevisions();
  ASSERT_TRUE(behind.ok());
  EXPECT_EQ(*behind, std::vector<std::string>{"d1"});
  // A commit that writes the row without counts: not behind in revision, but
  // still without counts.
  c.revision.revision = 2;
  c.write_row = true;
  ASSERT_TRUE((*s)->Commit(c).ok());
  rows = (*s)->ListDocuments();
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->front().revision, 2u);
  EXPECT_EQ(rows->front().nodes, 4u);
  EXPECT_FALSE(rows->front().counts.has_value());
  behind = (*s)->DocumentsBehindTheirRevisions();
  ASSERT_TRUE(behind.ok());
  EXPECT_EQ(*behind, std::vector<std::string>{"d1"});
  // One with them.
  server::DocumentCounts more = SomeCounts();
  more.links = 3;
  c.revision.revision = 3;
  c.counts = more;
  ASSERT_TRUE((*s)->Commit(c).ok());
  rows = (*s)->ListDocuments();
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->front().counts, more);
  behind = (*s)->DocumentsBehindTheirRevisions();
  ASSERT_TRUE(behind.ok());
  EXPECT_TRUE(behind->empty());
}

// Group commit: commits from many threads to different documents all land,
// in order per document, and a record that cannot be written (a revision
// that exists) fails its own caller only, whoever it was grouped with.
TEST(StoreTest, ConcurrentCommitsLandAndAFailureStaysWithItsCaller) {
  TempDir dir;
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  constexpr int kDocs = 6, kCommits = 150;
  for (int d = 0; d < kDocs; ++d) {
    server::DocumentRow row;
    row.id = "d" + std::to_string(d);
    row.name = row.id;
    row.owner = "alice";
    server::RevisionRow first;
    first.kind = first.op = "create";
    ASSERT_TRUE((*s)->CreateDocument(row, first, "").ok());
  }
  std::atomic<int> failures{0}, refused_duplicates{0};
  std::vector<std::thread> writers;
  for (int d = 0; d < kDocs; ++d) {
    writers.emplace_back([&, d] {
      for (int i = 1; i <= kCommits; ++i) {
        server::CommitRecord c;
        c.document = "d" + std::to_string(d);
        c.revision.revision = static_cast<std::uint64_t>(i);
        c.revision.kind = c.revision.op = "edit";
        c.revision.delta = std::string(100 + i, 'x');
        c.nodes = static_cast<std::uint64_t>(i);
        if (!(*s)->Commit(c).ok()) ++failures;
      }
    });
  }
  // One more writer keeps committing revision 0 again, which exists.
  writers.emplace_back([&] {
    for (int i = 0; i < kCommits; ++i) {
      server::CommitRecord c;
      c.document = "d0";
      c.revision.revision = 0;
      c.revision.kind = c.revision.op = "edit";
      if (!(*s)->Commit(c).ok()) ++refused_duplicates;
    }
  });
  for (auto& t : writers) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(refused_duplicates.load(), kCommits);
  for (int d = 0; d < kDocs; ++d) {
    auto revs = (*s)->Revisions("d" + std::to_string(d), 0, kCommits);
    ASSERT_TRUE(revs.ok());
    ASSERT_EQ(revs->size(), static_cast<std::size_t>(kCommits + 1));
    for (int i = 1; i <= kCommits; ++i) {
      EXPECT_EQ(revs->at(i).revision, static_cast<std::uint64_t>(i));
      EXPECT_EQ(revs->at(i).delta.size(), static_cast<std::size_t>(100 + i));
    }
    EXPECT_EQ(revs->at(0).kind, "create");
  }
}

// A store of a newer schema is refused before anything in it changes.
TEST(StoreTest, NewerSchemaIsLeftUntouched) {
  TempDir dir;
  std::string db = dir.path() + "/skeletonlab.db";
  Sql(db, kSchemaV1);
  Sql(db, "UPDATE meta SET value='99' WHERE key='schema_version'");
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(SchemaVersion(db), "99");
  // No column of version 2 was added.
  Sql(db, "INSERT INTO documents VALUES('d2', 'x', 'bob', 1, 1, 0, '', 0)");
}

}  // namespace
}  // namespace skeletonlab::testing
