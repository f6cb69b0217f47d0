// The store's conformance suite: the same checks, through the Store interface
// only, against every implementation (SQLite in a temporary directory, and
// PostgreSQL in a fresh database of a real server started for the run).
//
// What the stores must agree on includes the orders SQLite gives (documents
// and shares by id, stacks by user and stack, comments and annotations by
// key, reviews by user): orders of bytes, as std::string compares them, not
// of a database's collation. The PostgreSQL test server collates with ICU's
// en-US (testing/postgres_server.h), and the names below mix cases ("Bob"
// sorts before "alice" as bytes, after it in en-US) to tell the two apart.
//
// PostgreSQL that cannot start fails the postgres tests (never skips them).
#include <gtest/gtest.h>
#include <libpq-fe.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "store/store.h"
#include "testing/postgres_server.h"
#include "testing/test_util.h"

namespace skeletonlab::testing {
namespace {

using server::AnnotationRow;
using server::CommitRecord;
using server::DocumentCounts;
using server::DocumentRow;
using server::LoadedDocument;
using server::MeshRow;
using server::RevisionRow;
using server::StackChange;
using server::Store;
using server::StoredStack;
using Kind = AnnotationRow::Kind;
using Pairs = std::vector<std::pair<std::string, std::string>>;

// Times beyond 32 bits, as real ones are (milliseconds since 1970).
constexpr std::int64_t kT0 = 1'700'000'000'000;

// A fresh, empty directory under the system's temporary directory, removed
// with the object.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = (std::filesystem::temp_directory_path() /
             ("skeletonlab-conformance-" + std::to_string(rd()) + std::to_string(rd())))
                .string();
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The PostgreSQL server of the run: started by the first test that needs
// it, stopped by the suite's TearDownTestSuite. A failed start is kept, and
// fails every test that needs the server.
class SharedPostgres {
 public:
  static PostgresServer* Get(std::string* error) {
    if (!server_ && !tried_) {
      tried_ = true;
      server_ = PostgresServer::Start(&error_);
    }
    *error = error_;
    return server_.get();
  }
  static void Stop() {
    server_.reset();
    tried_ = false;
    error_.clear();
  }

 private:
  static inline std::unique_ptr<PostgresServer> server_;
  static inline bool tried_ = false;
  static inline std::string error_;
};

// A database name of the current test, unique in the run.
std::string UniqueDatabaseName() {
  static int counter = 0;
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "t" + std::to_string(++counter) + "_";
  for (char c : std::string(info->name()))
    name += std::isalnum(static_cast<unsigned char>(c))
                ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
                : '_';
  return name.substr(0, 48);  // PostgreSQL keeps 63 bytes of a name
}

// Bytes that no text column keeps: NULs, invalid UTF-8, quotes, a backslash.
std::string Bin(const std::string& tag) {
  static const char kOdd[] = {'\0', '\xff', '\xfe', '\0', '\x80', '\\', '\'', 'x', '\0'};
  return tag + std::string(kOdd, sizeof kOdd);
}

// `n` pseudo-random bytes (every value, zeros included).
std::string Large(std::size_t n, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::string out(n, '\0');
  for (char& c : out) c = static_cast<char>(gen() & 0xff);
  return out;
}

// Every byte value once.
std::string AllBytes() {
  std::string out;
  for (int i = 0; i < 256; ++i) out += static_cast<char>(i);
  return out;
}

// Readable and comparable forms of the rows, for failure messages.
std::string Printable(const std::string& s) {
  if (s.size() > 80)
    return "<" + std::to_string(s.size()) + " bytes #" +
           std::to_string(std::hash<std::string>{}(s)) + ">";
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

std::string Show(const std::optional<DocumentCounts>& c) {
  if (!c) return "no counts";
  std::string out = "counts";
  for (std::uint64_t v : {c->links, c->components, c->loops, c->branches, c->leaf, c->joint,
                          c->branching, c->articulation, c->isolated})
    out += " " + std::to_string(v);
  return out;
}

std::string Show(const DocumentRow& r) {
  return r.id + " | " + r.name + " | " + r.owner + " | " + std::to_string(r.create_time_ms) +
         " | " + std::to_string(r.update_time_ms) + " | r" + std::to_string(r.revision) +
         " | mesh " + r.mesh + " | " + std::to_string(r.nodes) + " nodes | " + Show(r.counts);
}

std::string Show(const RevisionRow& r) {
  return "r" + std::to_string(r.revision) + " | " + r.author + " | " + std::to_string(r.time_ms) +
         " | " + r.op + " | " + r.kind + " | " + r.summary + " | " + Printable(r.delta) + " | " +
         (r.of_revision ? "of r" + std::to_string(*r.of_revision) : "of none");
}

// Without seq (given by the store) and, for listings, without the state.
std::string Show(const AnnotationRow& a, bool with_state = true) {
  return std::string(a.kind == Kind::kComment ? "comment " : "review ") + a.key + " | r" +
         std::to_string(a.revision) + " | " + std::to_string(a.time_ms) + " | " + a.user +
         " | " + a.op + " | " + a.summary + " | " + std::to_string(a.nodes) +
         (with_state ? " | " + Printable(a.state) : "");
}

std::string Show(const StoredStack& s) {
  std::string out = s.user + "/" + std::to_string(s.stack) + ":";
  for (const auto& [seq, blob] : s.steps) out += " " + std::to_string(seq) + "=" + Printable(blob);
  return out;
}

template <typename T>
std::vector<std::string> ShowAll(const std::vector<T>& rows) {
  std::vector<std::string> out;
  for (const T& r : rows) out.push_back(Show(r));
  return out;
}

std::vector<std::string> ShowListed(const std::vector<AnnotationRow>& rows) {
  std::vector<std::string> out;
  for (const AnnotationRow& r : rows) out.push_back(Show(r, false));
  return out;
}

Pairs Sorted(Pairs p) {
  std::sort(p.begin(), p.end());
  return p;
}

DocumentCounts SomeCounts(std::uint64_t base = 1) {
  DocumentCounts c;
  c.links = base + 1;
  c.components = base;
  c.loops = 0;
  c.branches = base + 2;
  c.leaf = base + 3;
  c.joint = base + 4;
  c.branching = base + 5;
  c.articulation = base + 6;
  c.isolated = 5'000'000'000ULL + base;  // beyond 32 bits
  return c;
}

DocumentRow Row(const std::string& id, const std::string& owner = "alice") {
  DocumentRow r;
  r.id = id;
  r.name = "Name of " + id + " \xc3\xa9\xe2\x9c\x93";  // UTF-8: "é✓"
  r.owner = owner;
  r.create_time_ms = kT0;
  r.update_time_ms = kT0 + 1;
  r.revision = 0;
  r.nodes = 3;
  r.counts = SomeCounts();
  return r;
}

RevisionRow FirstRevision() {
  RevisionRow r;
  r.revision = 0;
  r.author = "alice";
  r.time_ms = kT0;
  r.op = "create";
  r.kind = "create";
  r.summary = "created";
  r.delta = Bin("create");
  return r;
}

std::string FirstSnapshot(const std::string& id) { return Bin("snapshot 0 of " + id); }

CommitRecord Edit(const std::string& doc, std::uint64_t revision, const std::string& author = "alice") {
  CommitRecord c;
  c.document = doc;
  c.revision.revision = revision;
  c.revision.author = author;
  c.revision.time_ms = kT0 + 1000 * static_cast<std::int64_t>(revision);
  c.revision.op = "move";
  c.revision.kind = "edit";
  c.revision.summary = "moved node " + std::to_string(revision);
  c.revision.delta = Bin("delta " + std::to_string(revision));
  c.update_time_ms = c.revision.time_ms;
  c.nodes = 3 + revision;
  return c;
}

StackChange Put(const std::string& user, int stack, std::uint64_t seq, const std::string& step) {
  return {StackChange::Kind::kPut, user, stack, seq, step};
}
StackChange Delete(const std::string& user, int stack, std::uint64_t seq) {
  return {StackChange::Kind::kDelete, user, stack, seq, ""};
}
StackChange DeleteThrough(const std::string& user, int stack, std::uint64_t seq) {
  return {StackChange::Kind::kDeleteThrough, user, stack, seq, ""};
}
StackChange Clear(const std::string& user, int stack) {
  return {StackChange::Kind::kClear, user, stack, 0, ""};
}

AnnotationRow Comment(const std::string& id, const std::string& state, std::uint64_t revision,
                      const std::string& user, const std::string& op,
                      const std::string& summary = "") {
  return {.kind = Kind::kComment,
          .key = id,
          .state = state,
          .revision = revision,
          .time_ms = kT0 + 1000 * static_cast<std::int64_t>(revision) + 7,
          .user = user,
          .op = op,
          .summary = summary};
}

AnnotationRow Review(const std::string& whose, const std::string& state, std::uint64_t revision,
                     const std::string& user, const std::string& op, std::uint64_t nodes) {
  return {.kind = Kind::kReview,
          .key = whose,
          .state = state,
          .revision = revision,
          .time_ms = kT0 + 1000 * static_cast<std::int64_t>(revision) + 9,
          .user = user,
          .op = op,
          .summary = op.empty() ? "" : op + " by " + user,
          .nodes = nodes};
}

class StoreConformanceTest : public ::testing::TestWithParam<std::string> {
 protected:
  static void TearDownTestSuite() { SharedPostgres::Stop(); }

  void SetUp() override {
    if (IsPostgres()) {
      std::string error;
      PostgresServer* pg = SharedPostgres::Get(&error);
      if (pg == nullptr)
        GTEST_FAIL() << "PostgreSQL did not start (the postgres store tests need "
                        "postgresql-15, see scripts/setup): "
                     << error;
      uri_ = pg->CreateDatabase(UniqueDatabaseName(), &error);
      ASSERT_FALSE(uri_.empty()) << error;
    } else {
      dir_ = std::make_unique<ScratchDir>();
    }
    ASSERT_NO_FATAL_FAILURE(Open());
  }

  void TearDown() override { store_.reset(); }

  bool IsPostgres() const { return GetParam() == "postgres"; }

  // A store on this test's data, beside the one open (or not).
  // On PostgreSQL, one server instance ("conformance") at one address, so a
  // reopened store is the same instance and takes its documents' leases back.
  StatusOr<std::unique_ptr<Store>> OpenAnother() {
    if (IsPostgres()) {
      server::PostgresOptions o;
      o.instance = "conformance";
      o.address = "127.0.0.1:1";
      return server::OpenPostgresStore(uri_, o);
    }
    return server::OpenSqliteStore(dir_->path(), server::SyncMode::kNormal);
  }
  void Open() {
    auto s = OpenAnother();
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    store_ = std::move(s).value();
    // A shared store writes only the documents whose lease it holds.
    auto rows = store_->ListDocuments();
    ASSERT_TRUE(rows.ok()) << rows.status().ToString();
    for (const DocumentRow& row : *rows) {
      auto lease = store_->AcquireLease(row.id);
      ASSERT_TRUE(lease.ok()) << lease.status().ToString();
      ASSERT_TRUE(lease->mine) << row.id;
    }
  }
  // Closes the store and opens it again on the same directory or database.
  void Reopen() {
    store_.reset();
    ASSERT_NO_FATAL_FAILURE(Open());
  }

  Store& store() { return *store_; }
  const std::string& uri() const { return uri_; }

  Status Create(const std::string& id, const std::string& owner = "alice") {
    return store().CreateDocument(Row(id, owner), FirstRevision(), FirstSnapshot(id));
  }
  // Revisions 1..last of `doc`, each an edit.
  Status Edits(const std::string& doc, std::uint64_t first, std::uint64_t last) {
    for (std::uint64_t r = first; r <= last; ++r) SKL_RETURN_IF_ERROR(store().Commit(Edit(doc, r)));
    return Status::Ok();
  }

  LoadedDocument Load(const std::string& id) {
    auto loaded = store().LoadDocument(id);
    EXPECT_TRUE(loaded.ok()) << loaded.status().ToString();
    return loaded.ok() ? std::move(loaded).value() : LoadedDocument{};
  }
  std::vector<std::string> Listed() {
    auto rows = store().ListDocuments();
    EXPECT_TRUE(rows.ok()) << rows.status().ToString();
    return rows.ok() ? ShowAll(*rows) : std::vector<std::string>{};
  }
  std::vector<std::string> Behind() {
    auto ids = store().DocumentsBehindTheirRevisions();
    EXPECT_TRUE(ids.ok()) << ids.status().ToString();
    return ids.ok() ? *ids : std::vector<std::string>{};
  }
  std::vector<std::string> RevisionsOf(const std::string& doc, std::uint64_t from,
                                       std::uint64_t to) {
    auto rows = store().Revisions(doc, from, to);
    EXPECT_TRUE(rows.ok()) << rows.status().ToString();
    return rows.ok() ? ShowAll(*rows) : std::vector<std::string>{};
  }
  std::vector<AnnotationRow> At(const std::string& doc, Kind kind, std::uint64_t revision) {
    auto rows = store().AnnotationsAt(doc, kind, revision);
    EXPECT_TRUE(rows.ok()) << rows.status().ToString();
    return rows.ok() ? *rows : std::vector<AnnotationRow>{};
  }
  std::vector<AnnotationRow> ListedNotes(const std::string& doc, std::uint64_t revision,
                                         std::uint64_t seq, std::size_t limit) {
    auto rows = store().ListedAnnotations(doc, revision, seq, limit);
    EXPECT_TRUE(rows.ok()) << rows.status().ToString();
    return rows.ok() ? *rows : std::vector<AnnotationRow>{};
  }
  std::optional<std::string> Request(const std::string& doc, const std::string& user,
                                     const std::string& id) {
    auto r = store().FindRequest(doc, user, id);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? *r : std::nullopt;
  }
  // What LoadDocument returns, in one comparable line.
  std::string Describe(const std::string& doc) {
    LoadedDocument d = Load(doc);
    std::string s = Show(d.row) + " / snapshot " + std::to_string(d.snapshot_revision) + " " +
                    Printable(d.snapshot);
    for (const std::string& r : ShowAll(d.revisions)) s += " / " + r;
    for (const std::string& r : ShowAll(d.stacks)) s += " / " + r;
    for (const auto& [k, v] : Sorted(d.selections)) s += " / selection " + k + "=" + Printable(v);
    for (const auto& [k, v] : d.comments) s += " / comment " + k + "=" + Printable(v);
    for (const auto& [k, v] : Sorted(d.shares)) s += " / share " + k + "=" + v;
    for (const auto& [k, v] : d.reviews) s += " / review " + k + "=" + Printable(v);
    return s;
  }
  Pairs SharesOf(const std::string& user) {
    auto r = store().SharesOf(user);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? *r : Pairs{};
  }

 private:
  std::unique_ptr<ScratchDir> dir_;
  std::string uri_;
  std::unique_ptr<Store> store_;
};

TEST_P(StoreConformanceTest, DocumentsAreCreatedListedLoadedRenamedAndDeleted) {
  EXPECT_TRUE(Listed().empty());
  EXPECT_CODE(store().LoadDocument("doc-a"), kNotFound);
  for (const char* id : {"doc-b", "doc-a", "Doc-C"}) ASSERT_OK(Create(id));
  EXPECT_EQ(Listed(), (std::vector<std::string>{Show(Row("Doc-C")), Show(Row("doc-a")),
                                                Show(Row("doc-b"))}));
  EXPECT_TRUE(Behind().empty());

  LoadedDocument d = Load("doc-b");
  EXPECT_EQ(Show(d.row), Show(Row("doc-b")));
  EXPECT_EQ(d.snapshot_revision, 0u);
  EXPECT_EQ(d.snapshot, FirstSnapshot("doc-b"));
  EXPECT_TRUE(d.revisions.empty());
  EXPECT_TRUE(d.stacks.empty());
  EXPECT_TRUE(d.selections.empty());
  EXPECT_TRUE(d.comments.empty());
  EXPECT_TRUE(d.shares.empty());
  EXPECT_TRUE(d.reviews.empty());
  EXPECT_EQ(RevisionsOf("doc-b", 0, 10), std::vector<std::string>{Show(FirstRevision())});

  ASSERT_OK(store().RenameDocument("doc-b", "Renamed \xe2\x9c\x93 'quoted'", kT0 + 5000));
  ASSERT_OK(store().SetDocumentMesh("doc-b", "mesh-1"));
  DocumentRow expected = Row("doc-b");
  expected.name = "Renamed \xe2\x9c\x93 'quoted'";
  expected.update_time_ms = kT0 + 5000;
  expected.mesh = "mesh-1";
  EXPECT_EQ(Show(Load("doc-b").row), Show(expected));
  ASSERT_OK(store().SetDocumentMesh("doc-b", ""));
  expected.mesh = "";
  EXPECT_EQ(Show(Load("doc-b").row), Show(expected));

  ASSERT_OK(store().DeleteDocument("doc-a"));
  EXPECT_CODE(store().LoadDocument("doc-a"), kNotFound);
  EXPECT_EQ(Listed(), (std::vector<std::string>{Show(Row("Doc-C")), Show(expected)}));
  // Created again, it starts afresh.
  ASSERT_OK(Create("doc-a"));
  EXPECT_EQ(Show(Load("doc-a").row), Show(Row("doc-a")));

  // A document without counts is named for repair.
  DocumentRow uncounted = Row("doc-d");
  uncounted.counts.reset();
  ASSERT_OK(store().CreateDocument(uncounted, FirstRevision(), ""));
  EXPECT_EQ(Show(Load("doc-d").row), Show(uncounted));
  EXPECT_EQ(Behind(), std::vector<std::string>{"doc-d"});
  EXPECT_EQ(Load("doc-d").snapshot, "");
}

TEST_P(StoreConformanceTest, CommitsAppendRevisionsAndLoadReadsFromTheLatestSnapshot) {
  ASSERT_OK(Create("d"));
  std::vector<std::string> expected;
  for (std::uint64_t r = 1; r <= 5; ++r) {
    CommitRecord c = Edit("d", r, r % 2 ? "alice" : "Bob");
    if (r == 4) {
      c.revision.op = c.revision.kind = "undo";
      c.revision.of_revision = 3;
    }
    if (r == 5) c.revision.delta.clear();  // an empty delta
    ASSERT_OK(store().Commit(c));
    expected.push_back(Show(c.revision));
  }
  EXPECT_EQ(RevisionsOf("d", 1, 5), expected);
  EXPECT_EQ(RevisionsOf("d", 2, 3), (std::vector<std::string>{expected[1], expected[2]}));
  EXPECT_EQ(RevisionsOf("d", 5, 100), std::vector<std::string>{expected[4]});
  EXPECT_TRUE(RevisionsOf("d", 6, 9).empty());
  EXPECT_TRUE(RevisionsOf("d", 3, 2).empty());
  EXPECT_TRUE(RevisionsOf("other", 0, 9).empty());

  // The row lags (no commit wrote it): the load reads the latest revision,
  // whose counts the store does not have.
  LoadedDocument d = Load("d");
  EXPECT_EQ(d.row.revision, 5u);
  EXPECT_EQ(d.row.update_time_ms, kT0 + 5000);
  EXPECT_FALSE(d.row.counts.has_value());
  EXPECT_EQ(d.snapshot_revision, 0u);
  EXPECT_EQ(d.snapshot, FirstSnapshot("d"));
  EXPECT_EQ(ShowAll(d.revisions), expected);
  EXPECT_EQ(Behind(), std::vector<std::string>{"d"});

  // A snapshot, with the commit of revision 6, of revision 5.
  CommitRecord six = Edit("d", 6);
  six.snapshot = Bin("snapshot 5");
  six.snapshot_revision = 5;
  ASSERT_OK(store().Commit(six));
  d = Load("d");
  EXPECT_EQ(d.row.revision, 6u);
  EXPECT_EQ(d.snapshot_revision, 5u);
  EXPECT_EQ(d.snapshot, Bin("snapshot 5"));
  EXPECT_EQ(ShowAll(d.revisions), std::vector<std::string>{Show(six.revision)});

  using Snap = std::pair<std::uint64_t, std::string>;
  for (std::uint64_t r : {0, 4}) {
    auto s = store().SnapshotAtOrBefore("d", r);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_EQ(*s, Snap(0, FirstSnapshot("d")));
  }
  for (std::uint64_t r : {5, 6, 1000}) {
    auto s = store().SnapshotAtOrBefore("d", r);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_EQ(*s, Snap(5, Bin("snapshot 5")));
  }
  EXPECT_CODE(store().SnapshotAtOrBefore("other", 5), kNotFound);
}

TEST_P(StoreConformanceTest, WrittenRowsAndTheirCountsNameTheDocumentsBehind) {
  ASSERT_OK(Create("a-doc"));
  DocumentRow uncounted = Row("b-doc");
  uncounted.counts.reset();
  ASSERT_OK(store().CreateDocument(uncounted, FirstRevision(), FirstSnapshot("b-doc")));
  ASSERT_OK(Create("c-doc"));
  EXPECT_EQ(Behind(), std::vector<std::string>{"b-doc"});

  // A commit that leaves the row: behind in revision.
  ASSERT_OK(store().Commit(Edit("a-doc", 1)));
  EXPECT_EQ(Behind(), (std::vector<std::string>{"a-doc", "b-doc"}));
  EXPECT_EQ(Show(store().ListDocuments()->front()), Show(Row("a-doc")));

  // One that writes it without counts: at its revision, still without counts.
  CommitRecord two = Edit("a-doc", 2);
  two.write_row = true;
  two.nodes = 6'000'000'000ULL;
  ASSERT_OK(store().Commit(two));
  DocumentRow expected = Row("a-doc");
  expected.revision = 2;
  expected.update_time_ms = two.update_time_ms;
  expected.nodes = 6'000'000'000ULL;
  expected.counts.reset();
  EXPECT_EQ(Show(store().ListDocuments()->front()), Show(expected));
  EXPECT_EQ(Behind(), (std::vector<std::string>{"a-doc", "b-doc"}));

  // One with counts.
  CommitRecord three = Edit("a-doc", 3);
  three.write_row = true;
  three.counts = SomeCounts(40);
  ASSERT_OK(store().Commit(three));
  expected.revision = 3;
  expected.update_time_ms = three.update_time_ms;
  expected.nodes = three.nodes;
  expected.counts = SomeCounts(40);
  EXPECT_EQ(Show(store().ListDocuments()->front()), Show(expected));
  EXPECT_EQ(Show(Load("a-doc").row), Show(expected));
  EXPECT_EQ(Behind(), std::vector<std::string>{"b-doc"});

  // The repair of a row: its revision, time, nodes and counts.
  ASSERT_OK(store().UpdateDocumentRow("b-doc", 0, kT0 + 77, 9, SomeCounts(7)));
  EXPECT_TRUE(Behind().empty());
  DocumentRow b = Row("b-doc");
  b.update_time_ms = kT0 + 77;
  b.nodes = 9;
  b.counts = SomeCounts(7);
  EXPECT_EQ(Show(Load("b-doc").row), Show(b));
  // The update time never goes back.
  ASSERT_OK(store().UpdateDocumentRow("b-doc", 0, kT0 - 5, 9, SomeCounts(7)));
  EXPECT_EQ(Show(Load("b-doc").row), Show(b));
  // Written without counts at a later revision: unknown again.
  ASSERT_OK(store().Commit(Edit("b-doc", 1)));
  ASSERT_OK(store().UpdateDocumentRow("b-doc", 1, kT0 + 1000, 10, std::nullopt));
  b.revision = 1;
  b.update_time_ms = kT0 + 1000;
  b.nodes = 10;
  b.counts.reset();
  EXPECT_EQ(Show(Load("b-doc").row), Show(b));
  EXPECT_EQ(Behind(), std::vector<std::string>{"b-doc"});
  // Counts written for the row's revision are its counts again.
  ASSERT_OK(store().UpdateDocumentRow("b-doc", 1, kT0 + 1000, 10, SomeCounts(8)));
  b.counts = SomeCounts(8);
  EXPECT_EQ(Show(Load("b-doc").row), Show(b));
  EXPECT_TRUE(Behind().empty());
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(Listed(), (std::vector<std::string>{Show(expected), Show(b), Show(Row("c-doc"))}));
}

TEST_P(StoreConformanceTest, UndoAndRedoStacksFollowTheirChangesInOrder) {
  ASSERT_OK(Create("d"));
  CommitRecord one = Edit("d", 1);
  one.stack_changes = {Put("alice", 0, 1, Bin("a1")), Put("alice", 0, 2, Bin("a2")),
                       Put("Bob", 0, 1, Bin("b1")), Put("alice", 1, 7, Bin("a-redo7")),
                       Put("alice", 0, 10, Bin("a10")), Put("alice", 0, 9, Bin("a9")),
                       Put("alice", 0, 3'000'000'000ULL, Bin("a-big")),
                       Put("alice", 0, 100, "")};
  ASSERT_OK(store().Commit(one));
  auto step = store().LoadStep("d", "alice", 0, 2);
  ASSERT_TRUE(step.ok()) << step.status().ToString();
  EXPECT_EQ(*step, Bin("a2"));
  step = store().LoadStep("d", "alice", 0, 3'000'000'000ULL);
  ASSERT_TRUE(step.ok()) << step.status().ToString();
  EXPECT_EQ(*step, Bin("a-big"));
  step = store().LoadStep("d", "alice", 0, 100);
  ASSERT_TRUE(step.ok()) << step.status().ToString();
  EXPECT_EQ(*step, "");
  EXPECT_CODE(store().LoadStep("d", "alice", 0, 3), kNotFound);
  EXPECT_CODE(store().LoadStep("d", "alice", 1, 1), kNotFound);
  EXPECT_CODE(store().LoadStep("d", "carol", 0, 1), kNotFound);
  EXPECT_CODE(store().LoadStep("other", "alice", 0, 1), kNotFound);

  // By user (bytes: "Bob" before "alice"), stack, and seq (as numbers).
  std::vector<std::string> stacks = {
      "Bob/0: 1=" + Printable(Bin("b1")),
      "alice/0: 1=" + Printable(Bin("a1")) + " 2=" + Printable(Bin("a2")) + " 9=" +
          Printable(Bin("a9")) + " 10=" + Printable(Bin("a10")) + " 100= 3000000000=" +
          Printable(Bin("a-big")),
      "alice/1: 7=" + Printable(Bin("a-redo7"))};
  EXPECT_EQ(ShowAll(Load("d").stacks), stacks);

  // Changes apply in their order: a put replaces, a delete removes one step,
  // a delete-through the oldest ones up to its seq, a clear a whole stack.
  CommitRecord two = Edit("d", 2);
  two.stack_changes = {Put("alice", 0, 2, Bin("a2 again")), Delete("alice", 0, 1),
                       DeleteThrough("alice", 0, 9), Clear("alice", 1),
                       Put("alice", 1, 8, Bin("a-redo8")), Put("Bob", 1, 5, Bin("b-redo5")),
                       Delete("Bob", 1, 5), Delete("Bob", 0, 42)};
  ASSERT_OK(store().Commit(two));
  stacks = {"Bob/0: 1=" + Printable(Bin("b1")),
            "alice/0: 10=" + Printable(Bin("a10")) + " 100= 3000000000=" +
                Printable(Bin("a-big")),
            "alice/1: 8=" + Printable(Bin("a-redo8"))};
  EXPECT_EQ(ShowAll(Load("d").stacks), stacks);
  EXPECT_CODE(store().LoadStep("d", "alice", 0, 2), kNotFound);
  EXPECT_CODE(store().LoadStep("d", "alice", 1, 7), kNotFound);

  CommitRecord three = Edit("d", 3);
  three.stack_changes = {DeleteThrough("alice", 0, 100), Clear("Bob", 0), Clear("nobody", 1)};
  ASSERT_OK(store().Commit(three));
  stacks = {"alice/0: 3000000000=" + Printable(Bin("a-big")),
            "alice/1: 8=" + Printable(Bin("a-redo8"))};
  EXPECT_EQ(ShowAll(Load("d").stacks), stacks);
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(ShowAll(Load("d").stacks), stacks);
  step = store().LoadStep("d", "alice", 1, 8);
  ASSERT_TRUE(step.ok()) << step.status().ToString();
  EXPECT_EQ(*step, Bin("a-redo8"));
}

TEST_P(StoreConformanceTest, SelectionsAreKeptPerUserAndDocument) {
  ASSERT_OK(Create("d"));
  ASSERT_OK(Create("e"));
  ASSERT_OK(store().PutSelection("d", "alice", Bin("sel a")));
  ASSERT_OK(store().PutSelection("d", "Bob", Bin("sel b")));
  ASSERT_OK(store().PutSelection("e", "alice", Bin("sel a in e")));
  ASSERT_OK(store().PutSelection("d", "alice", Bin("sel a 2")));
  ASSERT_OK(store().PutSelection("d", "dave", ""));
  // A commit's selections (nodes it deleted left them).
  CommitRecord c = Edit("d", 1);
  c.selections = {{"Bob", Bin("sel b after")}, {"carol", Bin("sel c")}};
  ASSERT_OK(store().Commit(c));
  const Pairs expected = {{"Bob", Bin("sel b after")},
                          {"alice", Bin("sel a 2")},
                          {"carol", Bin("sel c")},
                          {"dave", ""}};
  EXPECT_EQ(Sorted(Load("d").selections), expected);
  EXPECT_EQ(Load("e").selections, (Pairs{{"alice", Bin("sel a in e")}}));
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(Sorted(Load("d").selections), expected);
}

TEST_P(StoreConformanceTest, RequestIdsFindTheirStoredResponses) {
  ASSERT_OK(Create("d"));
  ASSERT_OK(Create("e"));
  CommitRecord c = Edit("d", 1);
  c.request_user = "alice";
  c.request_id = "req-1";
  c.request_response = Bin("response 1");
  ASSERT_OK(store().Commit(c));
  c = Edit("d", 2);
  c.request_user = "Bob";
  c.request_id = "req-1";  // the same id, another user's
  c.request_response = Bin("response of Bob");
  ASSERT_OK(store().Commit(c));
  ASSERT_OK(store().Commit(Edit("d", 3)));  // none
  EXPECT_EQ(Request("d", "alice", "req-1"), std::optional<std::string>(Bin("response 1")));
  EXPECT_EQ(Request("d", "Bob", "req-1"), std::optional<std::string>(Bin("response of Bob")));
  EXPECT_EQ(Request("d", "alice", "req-2"), std::nullopt);
  EXPECT_EQ(Request("d", "carol", "req-1"), std::nullopt);
  EXPECT_EQ(Request("e", "alice", "req-1"), std::nullopt);
  EXPECT_EQ(Request("d", "alice", ""), std::nullopt);
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(Request("d", "alice", "req-1"), std::optional<std::string>(Bin("response 1")));
}

TEST_P(StoreConformanceTest, AnnotationsAreJournaledReadAtRevisionsAndListed) {
  ASSERT_OK(Create("d"));
  ASSERT_OK(Create("e"));
  ASSERT_OK(Edits("d", 1, 2));
  ASSERT_OK(store().PutAnnotations("d", {}));
  // Revision 1: a comment and Bob's marks.
  ASSERT_OK(store().PutAnnotations(
      "d", {Comment("c1", Bin("c1 v1"), 1, "alice", "comment", "first!"),
            Review("Bob", Bin("marks b1"), 1, "Bob", "review", 4)}));
  // Revision 2: a reply, a second comment, alice's marks, and a change that
  // is journaled but not listed.
  ASSERT_OK(store().PutAnnotations(
      "d", {Comment("c1", Bin("c1 v2"), 2, "Bob", "reply", "me too"),
            Comment("c2", Bin("c2 v1"), 2, "alice", "comment"),
            Review("alice", Bin("marks a1"), 2, "alice", "review", 2),
            Review("Bob", Bin("marks b2"), 2, "", "", 0)}));
  // Revision 3, with its commit: c1 follows its node, Bob's marks go stale.
  CommitRecord three = Edit("d", 3);
  three.annotations = {Comment("c1", Bin("c1 v3"), 3, "alice", ""),
                       Review("Bob", Bin("marks b3"), 3, "alice", "", 0)};
  ASSERT_OK(store().Commit(three));
  // Still revision 3: c2 deleted, alice's marks cleared.
  ASSERT_OK(store().PutAnnotations(
      "d", {Comment("c2", "", 3, "alice", "delete-comment"),
            Review("alice", "", 3, "alice", "clear-review", 2)}));
  // Another document's.
  ASSERT_OK(store().PutAnnotations("e", {Comment("c1", Bin("e c1"), 0, "alice", "comment")}));

  LoadedDocument loaded = Load("d");
  EXPECT_EQ(loaded.comments, (Pairs{{"c1", Bin("c1 v3")}}));
  EXPECT_EQ(loaded.reviews, (Pairs{{"Bob", Bin("marks b3")}}));
  EXPECT_EQ(Load("e").comments, (Pairs{{"c1", Bin("e c1")}}));

  // Per key, the last change at or before the revision, when it left one;
  // by key (bytes: "Bob" before "alice").
  auto shown = [](const std::vector<AnnotationRow>& rows) {
    std::vector<std::string> out;
    for (const AnnotationRow& a : rows)
      out.push_back(a.key + " r" + std::to_string(a.revision) + " " +
                    std::to_string(a.time_ms) + " " + a.user + " " + Printable(a.state));
    return out;
  };
  auto line = [](const AnnotationRow& a) {
    return a.key + " r" + std::to_string(a.revision) + " " + std::to_string(a.time_ms) + " " +
           a.user + " " + Printable(a.state);
  };
  const AnnotationRow c1v1 = Comment("c1", Bin("c1 v1"), 1, "alice", "comment");
  const AnnotationRow c1v2 = Comment("c1", Bin("c1 v2"), 2, "Bob", "reply");
  const AnnotationRow c1v3 = Comment("c1", Bin("c1 v3"), 3, "alice", "");
  const AnnotationRow c2v1 = Comment("c2", Bin("c2 v1"), 2, "alice", "comment");
  EXPECT_TRUE(At("d", Kind::kComment, 0).empty());
  EXPECT_EQ(shown(At("d", Kind::kComment, 1)), std::vector<std::string>{line(c1v1)});
  EXPECT_EQ(shown(At("d", Kind::kComment, 2)),
            (std::vector<std::string>{line(c1v2), line(c2v1)}));
  EXPECT_EQ(shown(At("d", Kind::kComment, 3)), std::vector<std::string>{line(c1v3)});
  EXPECT_EQ(shown(At("d", Kind::kComment, 1000)), std::vector<std::string>{line(c1v3)});
  const AnnotationRow b1 = Review("Bob", Bin("marks b1"), 1, "Bob", "review", 4);
  const AnnotationRow b2 = Review("Bob", Bin("marks b2"), 2, "", "", 0);
  const AnnotationRow b3 = Review("Bob", Bin("marks b3"), 3, "alice", "", 0);
  const AnnotationRow a1 = Review("alice", Bin("marks a1"), 2, "alice", "review", 2);
  EXPECT_EQ(shown(At("d", Kind::kReview, 1)), std::vector<std::string>{line(b1)});
  EXPECT_EQ(shown(At("d", Kind::kReview, 2)), (std::vector<std::string>{line(b2), line(a1)}));
  EXPECT_EQ(shown(At("d", Kind::kReview, 3)), std::vector<std::string>{line(b3)});
  EXPECT_EQ(shown(At("e", Kind::kComment, 0)),
            std::vector<std::string>{line(Comment("c1", Bin("e c1"), 0, "alice", "comment"))});
  EXPECT_TRUE(At("e", Kind::kReview, 5).empty());
  EXPECT_TRUE(At("other", Kind::kComment, 5).empty());
  for (const AnnotationRow& a : At("d", Kind::kReview, 2)) EXPECT_EQ(a.kind, Kind::kReview);
  for (const AnnotationRow& a : At("d", Kind::kComment, 2)) EXPECT_EQ(a.kind, Kind::kComment);
  // The journal's order: seq grows with every change.
  {
    const std::uint64_t s1 = At("d", Kind::kComment, 1).at(0).seq;
    const std::uint64_t s2 = At("d", Kind::kComment, 2).at(0).seq;
    const std::uint64_t s3 = At("d", Kind::kComment, 3).at(0).seq;
    EXPECT_GT(s1, 0u);
    EXPECT_LT(s1, s2);
    EXPECT_LT(s2, s3);
  }

  // The listed changes (op not empty), newest first.
  const std::vector<std::string> listed = {
      Show(Review("alice", "", 3, "alice", "clear-review", 2), false),
      Show(Comment("c2", "", 3, "alice", "delete-comment"), false),
      Show(a1, false),
      Show(c2v1, false),
      Show(Comment("c1", "", 2, "Bob", "reply", "me too"), false),
      Show(b1, false),
      Show(Comment("c1", "", 1, "alice", "comment", "first!"), false)};
  std::vector<AnnotationRow> all = ListedNotes("d", 3, 0, 100);
  EXPECT_EQ(ShowListed(all), listed);
  ASSERT_EQ(all.size(), listed.size());
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_GT(all[i - 1].seq, all[i].seq) << i;
  EXPECT_EQ(ShowListed(ListedNotes("d", 1000, 0, 100)), listed);
  // At most `limit`.
  EXPECT_EQ(ShowListed(ListedNotes("d", 3, 0, 3)),
            std::vector<std::string>(listed.begin(), listed.begin() + 3));
  // All of a revision's and below, with seq 0.
  EXPECT_EQ(ShowListed(ListedNotes("d", 2, 0, 100)),
            std::vector<std::string>(listed.begin() + 2, listed.end()));
  EXPECT_EQ(ShowListed(ListedNotes("d", 1, 0, 1)),
            std::vector<std::string>(listed.begin() + 5, listed.begin() + 6));
  EXPECT_TRUE(ListedNotes("d", 0, 0, 100).empty());
  // A page from a position (revision, seq): the changes at or before it.
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(ShowListed(ListedNotes("d", all[i].revision, all[i].seq, 100)),
              std::vector<std::string>(listed.begin() + i, listed.end()))
        << "from entry " << i;
    EXPECT_EQ(ShowListed(ListedNotes("d", all[i].revision, all[i].seq, 2)),
              std::vector<std::string>(listed.begin() + i,
                                       listed.begin() + std::min(i + 2, listed.size())))
        << "from entry " << i;
  }
  EXPECT_EQ(ShowListed(ListedNotes("e", 5, 0, 100)),
            std::vector<std::string>{
                Show(Comment("c1", "", 0, "alice", "comment"), false)});

  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(ShowListed(ListedNotes("d", 3, 0, 100)), listed);
  EXPECT_EQ(shown(At("d", Kind::kReview, 2)), (std::vector<std::string>{line(b2), line(a1)}));
  EXPECT_EQ(Load("d").reviews, (Pairs{{"Bob", Bin("marks b3")}}));
}

TEST_P(StoreConformanceTest, SharesAreGrantedChangedAndRevoked) {
  for (const char* id : {"doc-a", "Doc-B", "doc-c"}) ASSERT_OK(Create(id));
  ASSERT_OK(store().PutShare("doc-a", "carol", "viewer"));
  ASSERT_OK(store().PutShare("Doc-B", "carol", "editor"));
  ASSERT_OK(store().PutShare("Doc-B", "Dave", "viewer"));
  ASSERT_OK(store().PutShare("doc-c", "Dave", "editor"));
  // By id (bytes: "Doc-B" before "doc-a").
  EXPECT_EQ(SharesOf("carol"), (Pairs{{"Doc-B", "editor"}, {"doc-a", "viewer"}}));
  EXPECT_EQ(SharesOf("Dave"), (Pairs{{"Doc-B", "viewer"}, {"doc-c", "editor"}}));
  EXPECT_TRUE(SharesOf("erin").empty());
  EXPECT_TRUE(SharesOf("dave").empty());
  // A new role replaces the old; an empty one revokes.
  ASSERT_OK(store().PutShare("doc-a", "carol", "editor"));
  ASSERT_OK(store().PutShare("Doc-B", "carol", ""));
  ASSERT_OK(store().PutShare("doc-c", "erin", ""));  // nothing to revoke
  EXPECT_EQ(SharesOf("carol"), (Pairs{{"doc-a", "editor"}}));
  EXPECT_EQ(Sorted(Load("Doc-B").shares), (Pairs{{"Dave", "viewer"}}));
  EXPECT_EQ(Sorted(Load("doc-a").shares), (Pairs{{"carol", "editor"}}));
  ASSERT_OK(store().PutShare("doc-a", "Bob", "viewer"));
  EXPECT_EQ(Sorted(Load("doc-a").shares), (Pairs{{"Bob", "viewer"}, {"carol", "editor"}}));
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(SharesOf("Dave"), (Pairs{{"Doc-B", "viewer"}, {"doc-c", "editor"}}));
  EXPECT_EQ(SharesOf("carol"), (Pairs{{"doc-a", "editor"}}));
}

TEST_P(StoreConformanceTest, ClipboardsArePerUser) {
  auto get = [&](const std::string& user) {
    auto c = store().GetClipboard(user);
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return c.ok() ? *c : std::nullopt;
  };
  EXPECT_EQ(get("alice"), std::nullopt);
  ASSERT_OK(store().PutClipboard("alice", Bin("clip a")));
  ASSERT_OK(store().PutClipboard("Bob", AllBytes()));
  EXPECT_EQ(get("alice"), std::optional<std::string>(Bin("clip a")));
  EXPECT_EQ(get("Bob"), std::optional<std::string>(AllBytes()));
  EXPECT_EQ(get("bob"), std::nullopt);
  ASSERT_OK(store().PutClipboard("alice", Bin("clip a 2")));
  EXPECT_EQ(get("alice"), std::optional<std::string>(Bin("clip a 2")));
  ASSERT_OK(store().PutClipboard("carol", ""));
  EXPECT_EQ(get("carol"), std::optional<std::string>(""));
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(get("alice"), std::optional<std::string>(Bin("clip a 2")));
  EXPECT_EQ(get("Bob"), std::optional<std::string>(AllBytes()));
  EXPECT_EQ(get("carol"), std::optional<std::string>(""));
}

TEST_P(StoreConformanceTest, MeshesAreContentAddressedAndKnowTheirUsers) {
  EXPECT_CODE(store().GetMesh("m1", true), kNotFound);
  EXPECT_CODE(store().GetMesh("m1", false), kNotFound);
  const MeshRow m1{"m1", "brain \xc3\xa9.obj", Bin("info 1"), Bin("data 1") + AllBytes()};
  ASSERT_OK(store().PutMesh(m1));
  // Putting an existing id changes nothing.
  ASSERT_OK(store().PutMesh({"m1", "other name", Bin("other info"), Bin("other data")}));
  ASSERT_OK(store().PutMesh({"m2", "empty.obj", "", ""}));
  auto show = [](const MeshRow& m) {
    return m.id + " | " + m.name + " | " + Printable(m.info) + " | " + Printable(m.data);
  };
  auto get = [&](const std::string& id, bool with_data) {
    auto m = store().GetMesh(id, with_data);
    EXPECT_TRUE(m.ok()) << m.status().ToString();
    return m.ok() ? show(*m) : std::string();
  };
  EXPECT_EQ(get("m1", true), show(m1));
  EXPECT_EQ(get("m1", false), show({m1.id, m1.name, m1.info, ""}));
  EXPECT_EQ(get("m2", true), show({"m2", "empty.obj", "", ""}));

  auto is_user = [&](const std::string& mesh, const std::string& user) {
    auto r = store().IsMeshUser(mesh, user);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() && *r;
  };
  EXPECT_FALSE(is_user("m1", "alice"));
  ASSERT_OK(store().AddMeshUser("m1", "alice"));
  ASSERT_OK(store().AddMeshUser("m1", "alice"));  // again: no-op
  ASSERT_OK(store().AddMeshUser("m1", "Bob"));
  EXPECT_TRUE(is_user("m1", "alice"));
  EXPECT_TRUE(is_user("m1", "Bob"));
  EXPECT_FALSE(is_user("m1", "bob"));
  EXPECT_FALSE(is_user("m2", "alice"));
  EXPECT_FALSE(is_user("m3", "alice"));
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(get("m1", true), show(m1));
  EXPECT_TRUE(is_user("m1", "alice"));
  EXPECT_FALSE(is_user("m2", "alice"));
}

// Blobs keep every byte, in every place the store keeps one, also when they
// are a few megabytes.
TEST_P(StoreConformanceTest, BinaryAndLargeBlobsRoundTrip) {
  const std::string big_snapshot = Large(3 << 20, 1), big_delta = Large((2 << 20) + 3, 2),
                    big_step = Large(1 << 20, 3), big_mesh = Large(5 << 20, 4),
                    big_state = Large(1 << 20, 5), big_response = Large(1 << 19, 6),
                    big_clip = Large(2 << 20, 7), big_selection = Large(1 << 20, 8);
  ASSERT_OK(store().CreateDocument(Row("d"), FirstRevision(), big_snapshot));
  CommitRecord c = Edit("d", 1);
  c.revision.delta = big_delta;
  c.stack_changes = {Put("alice", 0, 1, big_step), Put("alice", 0, 2, AllBytes())};
  c.selections = {{"alice", big_selection}};
  c.annotations = {Comment("c1", big_state, 1, "alice", "comment")};
  c.request_user = "alice";
  c.request_id = "big";
  c.request_response = big_response;
  c.snapshot = big_snapshot + AllBytes();
  c.snapshot_revision = 0;  // replaces the first (same revision)
  ASSERT_OK(store().Commit(c));
  ASSERT_OK(store().PutClipboard("alice", big_clip));
  ASSERT_OK(store().PutMesh({"big", "big.obj", AllBytes(), big_mesh}));

  auto check = [&] {
    auto revs = store().Revisions("d", 1, 1);
    ASSERT_TRUE(revs.ok()) << revs.status().ToString();
    ASSERT_EQ(revs->size(), 1u);
    EXPECT_TRUE(revs->front().delta == big_delta) << revs->front().delta.size();
    LoadedDocument d = Load("d");
    EXPECT_EQ(d.snapshot_revision, 0u);
    EXPECT_TRUE(d.snapshot == big_snapshot + AllBytes()) << d.snapshot.size();
    ASSERT_EQ(d.stacks.size(), 1u);
    ASSERT_EQ(d.stacks[0].steps.size(), 2u);
    EXPECT_TRUE(d.stacks[0].steps[0].second == big_step);
    EXPECT_EQ(d.stacks[0].steps[1].second, AllBytes());
    ASSERT_EQ(d.selections.size(), 1u);
    EXPECT_TRUE(d.selections[0].second == big_selection);
    ASSERT_EQ(d.comments.size(), 1u);
    EXPECT_TRUE(d.comments[0].second == big_state);
    auto at = At("d", Kind::kComment, 1);
    ASSERT_EQ(at.size(), 1u);
    EXPECT_TRUE(at[0].state == big_state);
    auto step = store().LoadStep("d", "alice", 0, 1);
    ASSERT_TRUE(step.ok()) << step.status().ToString();
    EXPECT_TRUE(*step == big_step);
    auto response = Request("d", "alice", "big");
    ASSERT_TRUE(response.has_value());
    EXPECT_TRUE(*response == big_response);
    auto snap = store().SnapshotAtOrBefore("d", 1);
    ASSERT_TRUE(snap.ok()) << snap.status().ToString();
    EXPECT_TRUE(snap->second == big_snapshot + AllBytes());
    auto clip = store().GetClipboard("alice");
    ASSERT_TRUE(clip.ok() && clip->has_value());
    EXPECT_TRUE(**clip == big_clip);
    auto mesh = store().GetMesh("big", true);
    ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
    EXPECT_EQ(mesh->info, AllBytes());
    EXPECT_TRUE(mesh->data == big_mesh) << mesh->data.size();
    mesh = store().GetMesh("big", false);
    ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
    EXPECT_EQ(mesh->info, AllBytes());
    EXPECT_TRUE(mesh->data.empty());
  };
  ASSERT_NO_FATAL_FAILURE(check());
  ASSERT_NO_FATAL_FAILURE(Reopen());
  ASSERT_NO_FATAL_FAILURE(check());
}

// A commit whose revision exists fails, and nothing else it carried is
// written; the store goes on.
TEST_P(StoreConformanceTest, AFailedCommitChangesNothingAndLaterCommitsWork) {
  ASSERT_OK(Create("d"));
  CommitRecord one = Edit("d", 1);
  one.stack_changes = {Put("alice", 0, 1, Bin("step 1"))};
  one.selections = {{"alice", Bin("sel 1")}};
  ASSERT_OK(store().Commit(one));
  ASSERT_OK(store().PutAnnotations("d", {Comment("c1", Bin("c1"), 1, "alice", "comment")}));
  ASSERT_OK(store().PutShare("d", "carol", "viewer"));
  const std::string loaded_before = Describe("d");
  const std::vector<std::string> listed_before = Listed();
  const std::vector<std::string> behind_before = Behind();
  const std::vector<std::string> journal_before = ShowListed(ListedNotes("d", 10, 0, 100));

  CommitRecord dup = Edit("d", 1);
  dup.revision.summary = "the duplicate";
  dup.write_row = true;
  dup.counts = SomeCounts(9);
  dup.update_time_ms = kT0 + 999'999;
  dup.stack_changes = {Clear("alice", 0), Put("Bob", 0, 1, Bin("dup step"))};
  dup.selections = {{"alice", Bin("dup sel")}, {"Bob", Bin("dup sel")}};
  dup.annotations = {Comment("c1", "", 1, "alice", "delete-comment"),
                     Comment("c9", Bin("dup"), 1, "alice", "comment")};
  dup.request_user = "alice";
  dup.request_id = "dup-request";
  dup.request_response = Bin("dup response");
  dup.snapshot = Bin("dup snapshot");
  dup.snapshot_revision = 1;
  EXPECT_FALSE(store().Commit(dup).ok());
  // Twice: a failure leaves nothing behind that fails the next one otherwise.
  EXPECT_FALSE(store().Commit(dup).ok());

  auto check_unchanged = [&] {
    EXPECT_EQ(Describe("d"), loaded_before);
    EXPECT_EQ(Listed(), listed_before);
    EXPECT_EQ(Behind(), behind_before);
    EXPECT_EQ(ShowListed(ListedNotes("d", 10, 0, 100)), journal_before);
    EXPECT_EQ(RevisionsOf("d", 1, 1), std::vector<std::string>{Show(one.revision)});
    EXPECT_EQ(Request("d", "alice", "dup-request"), std::nullopt);
    EXPECT_CODE(store().LoadStep("d", "Bob", 0, 1), kNotFound);
    EXPECT_TRUE(At("d", Kind::kComment, 1).size() == 1u &&
                At("d", Kind::kComment, 1)[0].key == "c1");
    auto snap = store().SnapshotAtOrBefore("d", 1);
    ASSERT_TRUE(snap.ok()) << snap.status().ToString();
    EXPECT_EQ(snap->first, 0u);
  };
  ASSERT_NO_FATAL_FAILURE(check_unchanged());

  // The next commits land, with everything they carry.
  CommitRecord two = Edit("d", 2);
  two.stack_changes = {Put("alice", 0, 2, Bin("step 2"))};
  two.request_user = "alice";
  two.request_id = "req-2";
  two.request_response = Bin("response 2");
  two.write_row = true;
  two.counts = SomeCounts(2);
  ASSERT_OK(store().Commit(two));
  ASSERT_OK(store().PutSelection("d", "alice", Bin("sel 2")));
  EXPECT_EQ(RevisionsOf("d", 1, 5),
            (std::vector<std::string>{Show(one.revision), Show(two.revision)}));
  EXPECT_EQ(Request("d", "alice", "req-2"), std::optional<std::string>(Bin("response 2")));
  EXPECT_TRUE(Behind().empty());
  LoadedDocument d = Load("d");
  EXPECT_EQ(d.row.revision, 2u);
  EXPECT_EQ(d.row.counts, std::optional<DocumentCounts>(SomeCounts(2)));
  EXPECT_EQ(d.selections, (Pairs{{"alice", Bin("sel 2")}}));
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(RevisionsOf("d", 1, 5),
            (std::vector<std::string>{Show(one.revision), Show(two.revision)}));
  EXPECT_EQ(Request("d", "alice", "dup-request"), std::nullopt);
}

// Commits from several threads to different documents all land, in order
// per document, with reads going on beside them; a record that cannot be
// written fails its own caller only.
TEST_P(StoreConformanceTest, ConcurrentCommitsToDifferentDocumentsAllLand) {
  constexpr int kDocs = 6, kCommits = 80;
  for (int d = 0; d < kDocs; ++d) ASSERT_OK(Create("d" + std::to_string(d)));
  std::atomic<int> failures{0}, refused{0}, failed_reads{0};
  std::atomic<bool> writing{true};
  std::vector<std::thread> threads;
  for (int d = 0; d < kDocs; ++d) {
    threads.emplace_back([&, d] {
      const std::string doc = "d" + std::to_string(d);
      for (int i = 1; i <= kCommits; ++i) {
        CommitRecord c = Edit(doc, static_cast<std::uint64_t>(i));
        c.revision.delta = std::string(100 + i, static_cast<char>(d));
        c.stack_changes = {Put("alice", 0, static_cast<std::uint64_t>(i), Bin(doc))};
        if (i > 3) c.stack_changes.push_back(DeleteThrough("alice", 0, i - 3));
        c.request_user = "alice";
        c.request_id = "r" + std::to_string(i);
        c.request_response = Bin(doc + " " + std::to_string(i));
        if (i % 10 == 0) {
          c.write_row = true;
          c.counts = SomeCounts(static_cast<std::uint64_t>(i));
        }
        if (!store().Commit(c).ok()) ++failures;
      }
    });
  }
  // One more keeps committing revision 0 of d0 again, which exists.
  threads.emplace_back([&] {
    for (int i = 0; i < kCommits; ++i) {
      CommitRecord c = Edit("d0", 0);
      c.stack_changes = {Put("mallory", 0, 1, "x")};
      if (!store().Commit(c).ok()) ++refused;
    }
  });
  std::thread reader([&] {
    while (writing) {
      if (!store().ListDocuments().ok()) ++failed_reads;
      if (!store().Revisions("d1", 0, kCommits).ok()) ++failed_reads;
      if (!store().LoadDocument("d2").ok()) ++failed_reads;
    }
  });
  for (auto& t : threads) t.join();
  writing = false;
  reader.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(refused.load(), kCommits);
  EXPECT_EQ(failed_reads.load(), 0);
  for (int d = 0; d < kDocs; ++d) {
    const std::string doc = "d" + std::to_string(d);
    auto revs = store().Revisions(doc, 0, kCommits + 10);
    ASSERT_TRUE(revs.ok()) << revs.status().ToString();
    ASSERT_EQ(revs->size(), static_cast<std::size_t>(kCommits + 1));
    EXPECT_EQ(revs->at(0).kind, "create");
    for (int i = 1; i <= kCommits; ++i) {
      EXPECT_EQ(revs->at(i).revision, static_cast<std::uint64_t>(i));
      EXPECT_EQ(revs->at(i).delta, std::string(100 + i, static_cast<char>(d)));
    }
    LoadedDocument loaded = Load(doc);
    EXPECT_EQ(loaded.row.revision, static_cast<std::uint64_t>(kCommits));
    ASSERT_EQ(loaded.stacks.size(), 1u) << doc;  // no step of mallory's
    std::vector<std::uint64_t> seqs;
    for (const auto& [seq, blob] : loaded.stacks[0].steps) seqs.push_back(seq);
    EXPECT_EQ(seqs, (std::vector<std::uint64_t>{kCommits - 2, kCommits - 1, kCommits}));
    EXPECT_EQ(Request(doc, "alice", "r" + std::to_string(kCommits)),
              std::optional<std::string>(Bin(doc + " " + std::to_string(kCommits))));
  }
  EXPECT_TRUE(Behind().empty());
}

// Everything the store holds is there after it is closed and opened again.
TEST_P(StoreConformanceTest, ReopeningSeesEverything) {
  const std::vector<std::string> docs = {"doc-a", "Doc-B"};
  const std::vector<std::string> users = {"alice", "Bob", "carol"};
  for (const std::string& doc : docs) {
    ASSERT_OK(Create(doc));
    for (std::uint64_t r = 1; r <= 4; ++r) {
      CommitRecord c = Edit(doc, r, users[r % users.size()]);
      c.stack_changes = {Put(c.revision.author, 0, r, Bin("step " + doc))};
      c.selections = {{c.revision.author, Bin("sel " + std::to_string(r))}};
      c.annotations = {Review(c.revision.author, Bin("m"), r, c.revision.author, "", 0)};
      c.request_user = c.revision.author;
      c.request_id = "req-" + std::to_string(r);
      c.request_response = Bin("resp " + doc);
      if (r == 3) {
        c.snapshot = Bin("snap 2 " + doc);
        c.snapshot_revision = 2;
        c.write_row = true;
        c.counts = SomeCounts(r);
      }
      ASSERT_OK(store().Commit(c));
    }
    ASSERT_OK(store().PutAnnotations(doc, {Comment("c1", Bin("c"), 4, "alice", "comment", "hi")}));
    ASSERT_OK(store().PutShare(doc, "carol", "viewer"));
  }
  ASSERT_OK(store().RenameDocument("Doc-B", "B renamed", kT0 + 123'456));
  ASSERT_OK(store().SetDocumentMesh("Doc-B", "m1"));
  ASSERT_OK(store().PutMesh({"m1", "m1.obj", Bin("info"), Bin("data")}));
  ASSERT_OK(store().AddMeshUser("m1", "Bob"));
  ASSERT_OK(store().PutClipboard("carol", Bin("clip")));

  auto everything = [&] {
    std::vector<std::string> out = Listed();
    for (const std::string& id : Behind()) out.push_back("behind " + id);
    for (const std::string& doc : docs) {
      out.push_back(Describe(doc));
      for (const std::string& r : RevisionsOf(doc, 0, 100)) out.push_back(r);
      for (Kind kind : {Kind::kComment, Kind::kReview})
        for (const AnnotationRow& a : At(doc, kind, 100))
          out.push_back(Show(a) + " seq " + std::to_string(a.seq));
      for (const AnnotationRow& a : ListedNotes(doc, 100, 0, 100))
        out.push_back(Show(a, false) + " seq " + std::to_string(a.seq));
      for (std::uint64_t r = 1; r <= 4; ++r) {
        const std::string& user = users[r % users.size()];
        auto resp = Request(doc, user, "req-" + std::to_string(r));
        out.push_back("request " + user + " " + (resp ? Printable(*resp) : "none"));
        auto step = store().LoadStep(doc, user, 0, r);
        out.push_back("step " + (step.ok() ? Printable(*step) : step.status().ToString()));
      }
      auto snap = store().SnapshotAtOrBefore(doc, 2);
      out.push_back(snap.ok() ? "snapshot at 2: " + std::to_string(snap->first) + " " +
                                    Printable(snap->second)
                              : snap.status().ToString());
    }
    for (const std::string& user : users) {
      for (const auto& [doc, role] : SharesOf(user))
        out.push_back("shared with " + user + ": " + doc + " " + role);
      auto clip = store().GetClipboard(user);
      out.push_back("clipboard " + user + " " +
                    (clip.ok() ? (*clip ? Printable(**clip) : "none") : clip.status().ToString()));
      auto is = store().IsMeshUser("m1", user);
      out.push_back("mesh user " + user + " " +
                    (is.ok() ? std::to_string(*is) : is.status().ToString()));
    }
    auto mesh = store().GetMesh("m1", true);
    out.push_back(mesh.ok() ? "mesh " + mesh->name + Printable(mesh->info) + Printable(mesh->data)
                            : mesh.status().ToString());
    return out;
  };
  const std::vector<std::string> before = everything();
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(everything(), before);
  // It goes on where it was.
  ASSERT_OK(store().Commit(Edit("doc-a", 5)));
  EXPECT_EQ(Load("doc-a").row.revision, 5u);
}

// One SQLite store on a directory at a time; the next may open it once the
// first is closed. A PostgreSQL store is shared: a second one opens, sees the
// documents, and may not write the ones the first holds (more in the lease
// tests below).
TEST_P(StoreConformanceTest, ASecondStoreIsRefusedOrSharesWithoutWriting) {
  ASSERT_OK(Create("d"));
  {
    server::PostgresOptions o;
    o.instance = "another";
    o.address = "127.0.0.1:2";
    auto second = IsPostgres() ? server::OpenPostgresStore(uri(), o) : OpenAnother();
    if (IsPostgres()) {
      ASSERT_TRUE(second.ok()) << second.status().ToString();
      EXPECT_TRUE((*second)->shared());
      EXPECT_EQ(ShowAll(*(*second)->ListDocuments()), Listed());
      EXPECT_EQ((*second)->Commit(Edit("d", 1)).reason(), "LEASE_LOST");
    } else {
      EXPECT_FALSE(store().shared());
      EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition)
          << second.status().ToString();
    }
  }
  // The first is undisturbed.
  ASSERT_OK(store().Commit(Edit("d", 1)));
  EXPECT_EQ(Load("d").row.revision, 1u);
  ASSERT_NO_FATAL_FAILURE(Reopen());
  EXPECT_EQ(Load("d").row.revision, 1u);
}

INSTANTIATE_TEST_SUITE_P(Stores, StoreConformanceTest, ::testing::Values("sqlite", "postgres"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// What only the PostgreSQL store has: its refusal of a newer schema, and of
// a database it cannot reach.
class PostgresStoreTest : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { SharedPostgres::Stop(); }
  void SetUp() override {
    std::string error;
    pg_ = SharedPostgres::Get(&error);
    if (pg_ == nullptr)
      GTEST_FAIL() << "PostgreSQL did not start (the postgres store tests need "
                      "postgresql-15, see scripts/setup): "
                   << error;
  }
  // Runs `sql` on the database at `uri`; the rows it changed, or -1 (with a
  // test failure).
  static int Sql(const std::string& uri, const std::string& sql) {
    PGconn* conn = PQconnectdb(uri.c_str());
    int rows = -1;
    if (PQstatus(conn) != CONNECTION_OK) {
      ADD_FAILURE() << "connecting to " << uri << ": " << PQerrorMessage(conn);
    } else {
      PGresult* r = PQexec(conn, sql.c_str());
      if (PQresultStatus(r) == PGRES_COMMAND_OK) {
        rows = std::atoi(PQcmdTuples(r));
      } else {
        ADD_FAILURE() << sql << ": " << PQerrorMessage(conn);
      }
      PQclear(r);
    }
    PQfinish(conn);
    return rows;
  }
  static std::string Value(const std::string& uri, const std::string& sql) {
    PGconn* conn = PQconnectdb(uri.c_str());
    std::string value = "<error>";
    if (PQstatus(conn) == CONNECTION_OK) {
      PGresult* r = PQexec(conn, sql.c_str());
      if (PQresultStatus(r) == PGRES_TUPLES_OK && PQntuples(r) == 1) value = PQgetvalue(r, 0, 0);
      PQclear(r);
    }
    PQfinish(conn);
    return value;
  }

  PostgresServer* pg_ = nullptr;
};

TEST_F(PostgresStoreTest, ANewerSchemaIsRefusedAndLeftAlone) {
  std::string error;
  const std::string uri = pg_->CreateDatabase(UniqueDatabaseName(), &error);
  ASSERT_FALSE(uri.empty()) << error;
  {
    auto s = server::OpenPostgresStore(uri);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_OK((*s)->CreateDocument(Row("d"), FirstRevision(), FirstSnapshot("d")));
  }
  ASSERT_EQ(Sql(uri, "UPDATE meta SET value='99' WHERE key='schema_version'"), 1);
  auto s = server::OpenPostgresStore(uri);
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition) << s.status().ToString();
  EXPECT_NE(s.status().message().find("newer"), std::string::npos) << s.status().ToString();
  EXPECT_EQ(Value(uri, "SELECT value FROM meta WHERE key='schema_version'"), "99");
  EXPECT_EQ(Value(uri, "SELECT count(*) FROM documents"), "1");
  // Back at a version it knows, it opens (upgraded) with its data.
  ASSERT_EQ(Sql(uri, "UPDATE meta SET value='1' WHERE key='schema_version'"), 1);
  s = server::OpenPostgresStore(uri);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  auto rows = (*s)->ListDocuments();
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  EXPECT_EQ(rows->size(), 1u);
}

// Two server instances on one database, by their stores: instance "a" at
// one address, "b" at another, leases of `lease_ms`.
struct TwoInstances {
  std::unique_ptr<Store> a, b;
};
TwoInstances OpenTwo(const std::string& uri, std::int64_t lease_ms) {
  TwoInstances t;
  server::PostgresOptions o;
  o.lease_ms = lease_ms;
  o.instance = "a";
  o.address = "127.0.0.1:7001";
  auto a = server::OpenPostgresStore(uri, o);
  EXPECT_TRUE(a.ok()) << a.status().ToString();
  o.instance = "b";
  o.address = "127.0.0.1:7002";
  auto b = server::OpenPostgresStore(uri, o);
  EXPECT_TRUE(b.ok()) << b.status().ToString();
  if (a.ok()) t.a = std::move(a).value();
  if (b.ok()) t.b = std::move(b).value();
  return t;
}

std::uint64_t LatestRevision(Store& store, const std::string& doc) {
  auto loaded = store.LoadDocument(doc);
  EXPECT_TRUE(loaded.ok()) << loaded.status().ToString();
  return loaded.ok() ? loaded->row.revision : 0;
}

// Several stores open one database; each document is written by the one
// instance that holds its lease, and an instance that lost it writes nothing.
TEST_F(PostgresStoreTest, LeasesFenceEveryWriteOfAnInstanceThatLostTheDocument) {
  std::string error;
  const std::string uri = pg_->CreateDatabase(UniqueDatabaseName(), &error);
  ASSERT_FALSE(uri.empty()) << error;
  TwoInstances t = OpenTwo(uri, 400);
  ASSERT_TRUE(t.a && t.b);
  EXPECT_TRUE(t.a->shared());
  ASSERT_OK(t.a->CreateDocument(Row("d"), FirstRevision(), FirstSnapshot("d")));
  ASSERT_OK(t.a->Commit(Edit("d", 1)));
  // b sees a's lease, with a's address, and may not write.
  auto seen = t.b->AcquireLease("d");
  ASSERT_TRUE(seen.ok()) << seen.status().ToString();
  EXPECT_FALSE(seen->mine);
  EXPECT_EQ(seen->holder, "a");
  EXPECT_EQ(seen->address, "127.0.0.1:7001");
  EXPECT_EQ(seen->epoch, 1u);
  EXPECT_GT(seen->remaining_ms, 0);
  CommitRecord with_row = Edit("d", 2, "bob");
  with_row.write_row = true;  // as every commit on a shared store
  Status refused = t.b->Commit(with_row);
  EXPECT_EQ(refused.code(), StatusCode::kUnavailable) << refused.ToString();
  EXPECT_EQ(refused.reason(), "LEASE_LOST");
  for (Status st : {t.b->PutSelection("d", "bob", "sel"), t.b->PutShare("d", "bob", "editor"),
                    t.b->RenameDocument("d", "stolen", kT0),
                    t.b->UpdateDocumentRow("d", 9, kT0, 1, std::nullopt)})
    EXPECT_EQ(st.reason(), "LEASE_LOST") << st.ToString();
  EXPECT_EQ(LatestRevision(*t.a, "d"), 1u);
  // Renewed, a keeps it past its length.
  for (int i = 0; i < 6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    auto lost = t.a->RenewLeases();
    ASSERT_TRUE(lost.ok()) << lost.status().ToString();
    EXPECT_TRUE(lost->empty());
  }
  seen = t.b->AcquireLease("d");
  ASSERT_TRUE(seen.ok());
  EXPECT_FALSE(seen->mine);
  // Not renewed (a paused, say), it expires and b takes it, with a new epoch.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto taken = t.b->AcquireLease("d");
  ASSERT_TRUE(taken.ok()) << taken.status().ToString();
  EXPECT_TRUE(taken->mine);
  EXPECT_EQ(taken->epoch, 2u);
  EXPECT_TRUE(t.b->Holds("d"));
  // a comes back: every write of the document is refused and changes nothing.
  EXPECT_TRUE(t.a->Holds("d"));  // it does not know yet
  refused = t.a->Commit(Edit("d", 2, "alice"));
  EXPECT_EQ(refused.reason(), "LEASE_LOST") << refused.ToString();
  EXPECT_FALSE(t.a->Holds("d"));
  EXPECT_EQ(t.a->PutAnnotations("d", {AnnotationRow{.kind = Kind::kComment,
                                                    .key = "c1",
                                                    .state = Bin("comment"),
                                                    .revision = 1,
                                                    .time_ms = kT0,
                                                    .user = "alice",
                                                    .op = "comment"}})
                .reason(),
            "LEASE_LOST");
  EXPECT_EQ(t.a->DeleteDocument("d").reason(), "LEASE_LOST");
  auto lost = t.a->RenewLeases();
  ASSERT_TRUE(lost.ok());
  EXPECT_EQ(*lost, std::vector<std::string>{"d"});
  // One history: b goes on from a's last revision.
  LoadedDocument d = [&] {
    auto l = t.b->LoadDocument("d");
    EXPECT_TRUE(l.ok());
    return l.ok() ? std::move(l).value() : LoadedDocument{};
  }();
  EXPECT_EQ(d.row.revision, 1u);
  EXPECT_TRUE(d.comments.empty());
  auto listed = t.a->ListDocuments();
  ASSERT_TRUE(listed.ok());
  EXPECT_NE(listed->at(0).revision, 2u);  // the refused commits wrote no row either
  ASSERT_OK(t.b->Commit(with_row));
  EXPECT_EQ(LatestRevision(*t.a, "d"), 2u);
  listed = t.a->ListDocuments();
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(listed->at(0).revision, 2u);
  EXPECT_EQ(listed->at(0).nodes, with_row.nodes);
  // a asks again: b holds it now.
  seen = t.a->AcquireLease("d");
  ASSERT_TRUE(seen.ok());
  EXPECT_FALSE(seen->mine);
  EXPECT_EQ(seen->address, "127.0.0.1:7002");
}

TEST_F(PostgresStoreTest, AReleasedLeaseIsTakenAtOnceAndALeaseAtOnesOwnAddressToo) {
  std::string error;
  const std::string uri = pg_->CreateDatabase(UniqueDatabaseName(), &error);
  ASSERT_FALSE(uri.empty()) << error;
  TwoInstances t = OpenTwo(uri, 60'000);
  ASSERT_TRUE(t.a && t.b);
  ASSERT_OK(t.a->CreateDocument(Row("d"), FirstRevision(), FirstSnapshot("d")));
  ASSERT_OK(t.a->CreateDocument(Row("e"), FirstRevision(), FirstSnapshot("e")));
  // A shutdown releases: the other instance need not wait a minute.
  ASSERT_OK(t.a->ReleaseLease("d"));
  EXPECT_FALSE(t.a->Holds("d"));
  auto taken = t.b->AcquireLease("d");
  ASSERT_TRUE(taken.ok()) << taken.status().ToString();
  EXPECT_TRUE(taken->mine);
  EXPECT_EQ(taken->epoch, 2u);
  // A copy loaded under an older lease writes nothing, even where the
  // instance holds the lease now.
  EXPECT_EQ(t.b->PutSelection("d", "bob", "old copy", 1).reason(), "LEASE_LOST");
  CommitRecord old_copy = Edit("d", 1);
  old_copy.lease_epoch = 1;
  EXPECT_EQ(t.b->Commit(old_copy).reason(), "LEASE_LOST");
  EXPECT_TRUE(t.b->Holds("d"));
  ASSERT_OK(t.b->PutSelection("d", "bob", "current copy", 2));
  old_copy.lease_epoch = 2;
  ASSERT_OK(t.b->Commit(old_copy));
  // A server restarted at a's address after a crash takes a's leases: the
  // earlier process cannot be listening there any more.
  server::PostgresOptions o;
  o.lease_ms = 60'000;
  o.instance = "a-restarted";
  o.address = "127.0.0.1:7001";
  auto restarted = server::OpenPostgresStore(uri, o);
  ASSERT_TRUE(restarted.ok()) << restarted.status().ToString();
  auto again = (*restarted)->AcquireLease("e");
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_TRUE(again->mine);
  EXPECT_EQ(again->epoch, 2u);
  EXPECT_EQ(t.a->Commit(Edit("e", 1)).reason(), "LEASE_LOST");
  ASSERT_OK((*restarted)->Commit(Edit("e", 1)));
  // But not b's, at another address, unexpired.
  auto not_b = (*restarted)->AcquireLease("d");
  ASSERT_TRUE(not_b.ok());
  EXPECT_FALSE(not_b->mine);
  // No document, no lease.
  EXPECT_EQ(t.b->AcquireLease("nothing").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(Value(uri, "SELECT count(*) FROM leases WHERE doc='nothing'"), "0");
  // A deleted document's lease goes with it.
  ASSERT_OK(t.b->DeleteDocument("d"));
  EXPECT_EQ(Value(uri, "SELECT count(*) FROM leases WHERE doc='d'"), "0");
}

// A takeover waits for a write in flight, and the write's fence holds: the
// old holder's transaction either commits before the new epoch, or not at
// all. Many rounds of a racing commit against a takeover.
TEST_F(PostgresStoreTest, ATakeoverAndACommitNeverBothSucceedOutOfOrder) {
  std::string error;
  const std::string uri = pg_->CreateDatabase(UniqueDatabaseName(), &error);
  ASSERT_FALSE(uri.empty()) << error;
  TwoInstances t = OpenTwo(uri, 100);
  ASSERT_TRUE(t.a && t.b);
  ASSERT_OK(t.a->CreateDocument(Row("d"), FirstRevision(), FirstSnapshot("d")));
  Store* holder = t.a.get();
  Store* other = t.b.get();
  std::uint64_t revision = 0;
  for (int round = 0; round < 20; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(120));  // the lease expires
    std::atomic<bool> committed{false};
    std::thread writer([&] {
      committed = holder->Commit(Edit("d", revision + 1)).ok();
    });
    auto taken = other->AcquireLease("d");
    writer.join();
    ASSERT_TRUE(taken.ok()) << taken.status().ToString();
    ASSERT_TRUE(taken->mine);
    // Whatever the order, what the new holder loads is all there is.
    const std::uint64_t stored = LatestRevision(*other, "d");
    EXPECT_EQ(stored, revision + (committed ? 1 : 0)) << "round " << round;
    revision = stored;
    EXPECT_EQ(holder->Commit(Edit("d", revision + 1)).reason(), "LEASE_LOST");
    std::swap(holder, other);
  }
}

TEST_F(PostgresStoreTest, AnUnreachableDatabaseIsUnavailable) {
  // A socket directory that does not exist: no server there.
  auto s = server::OpenPostgresStore("postgresql:///skeletonlab?host=" + pg_->socket_dir() +
                                     "/nowhere&user=" + pg_->user());
  EXPECT_EQ(s.status().code(), StatusCode::kUnavailable) << s.status().ToString();
}

TEST(PostgresUriTest, TellsPostgresUrisFromDirectories) {
  EXPECT_TRUE(server::IsPostgresUri("postgresql:///skeletonlab?host=/run/postgresql"));
  EXPECT_TRUE(server::IsPostgresUri("postgres://db.example.org:5432/skeletonlab"));
  EXPECT_FALSE(server::IsPostgresUri("/var/lib/skeletonlab"));
  EXPECT_FALSE(server::IsPostgresUri("data/postgresql://"));
  EXPECT_FALSE(server::IsPostgresUri(""));
}

}  // namespace
}  // namespace skeletonlab::testing
