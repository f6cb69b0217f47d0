// The embedded store's commit journal (server/store/commit_journal.h): the
// record codec, the file's framing and its torn tails, all-or-nothing appends,
// and, through the store, that a commit acknowledged from the journal alone
// survives kill -9 of its process and is in SQLite after the next open.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "server_test_util.h"
#include "store/commit_journal.h"
#include "store/store.h"

namespace skeletonlab::testing {
namespace {

using server::CommitJournal;
using server::CommitRecord;

// Every field set, with bytes that are not text.
CommitRecord Everything() {
  CommitRecord r;
  r.document = "doc-1";
  r.revision.revision = 300;
  r.revision.author = "alice";
  r.revision.time_ms = 1'700'000'000'123;
  r.revision.op = "move+link";
  r.revision.kind = "edit";
  r.revision.summary = "moved 2 nodes";
  r.revision.delta = std::string("\0\x01\xff delta", 9);
  r.revision.of_revision = 299;
  r.update_time_ms = 1'700'000'000'124;
  r.nodes = 1'000'000;
  r.counts = server::DocumentCounts{1, 2, 3, 4, 5, 6, 7, 8, 9};
  r.stack_changes = {{server::StackChange::Kind::kPut, "alice", 0, 17, std::string("\0step", 5)},
                     {server::StackChange::Kind::kDeleteThrough, "bob", 1, 3, ""},
                     {server::StackChange::Kind::kClear, "carol", 1, 0, ""}};
  r.selections = {{"alice", std::string("\0sel", 4)}, {"bob", ""}};
  r.annotations = {{.kind = server::AnnotationRow::Kind::kReview,
                    .key = "bob",
                    .state = "marks",
                    .revision = 300,
                    .time_ms = 5,
                    .user = "alice",
                    .op = "review",
                    .summary = "reviewed",
                    .nodes = 12,
                    .seq = 4}};
  r.request_user = "alice";
  r.request_id = "req-9";
  r.request_response = std::string("\0resp", 5);
  r.lease_epoch = 7;
  r.snapshot = std::string("\0snap", 5);
  r.snapshot_revision = 299;
  r.write_row = true;
  return r;
}

std::string Describe(const CommitRecord& r) {
  std::string s = r.document + "|" + std::to_string(r.revision.revision) + "|" + r.revision.author +
                  "|" + std::to_string(r.revision.time_ms) + "|" + r.revision.op + "|" +
                  r.revision.kind + "|" + r.revision.summary + "|" + r.revision.delta + "|" +
                  (r.revision.of_revision ? std::to_string(*r.revision.of_revision) : "-") + "|" +
                  std::to_string(r.update_time_ms) + "|" + std::to_string(r.nodes) + "|";
  if (r.counts)
    for (auto v : {r.counts->links, r.counts->components, r.counts->loops, r.counts->branches,
                   r.counts->leaf, r.counts->joint, r.counts->branching, r.counts->articulation,
                   r.counts->isolated})
      s += std::to_string(v) + ",";
  for (const auto& c : r.stack_changes)
    s += "|" + std::to_string(static_cast<int>(c.kind)) + c.user + std::to_string(c.stack) +
         std::to_string(c.seq) + c.step;
  for (const auto& [u, b] : r.selections) s += "|" + u + "=" + b;
  for (const auto& a : r.annotations)
    s += "|" + std::to_string(static_cast<int>(a.kind)) + a.key + a.state +
         std::to_string(a.revision) + std::to_string(a.time_ms) + a.user + a.op + a.summary +
         std::to_string(a.nodes) + std::to_string(a.seq);
  s += "|" + r.request_user + "|" + r.request_id + "|" + r.request_response + "|" +
       std::to_string(r.lease_epoch) + "|" + (r.snapshot ? *r.snapshot : "-") + "|" +
       std::to_string(r.snapshot_revision) + "|" + (r.write_row ? "row" : "-");
  return s;
}

TEST(CommitJournalTest, RecordsRoundTripWithEveryField) {
  for (const CommitRecord& r : {Everything(), CommitRecord{}}) {
    auto back = server::DecodeCommitRecord(server::EncodeCommitRecord(r));
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(Describe(*back), Describe(r));
  }
}

TEST(CommitJournalTest, TruncatedOrMalformedRecordsAreDataLoss) {
  const std::string bytes = server::EncodeCommitRecord(Everything());
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_EQ(server::DecodeCommitRecord(bytes.substr(0, n)).status().code(), StatusCode::kDataLoss)
        << "prefix of " << n << " bytes";
  EXPECT_EQ(server::DecodeCommitRecord(bytes + "x").status().code(), StatusCode::kDataLoss);
  std::string other_format = bytes;
  other_format[0] = 9;
  EXPECT_EQ(server::DecodeCommitRecord(other_format).status().code(), StatusCode::kDataLoss);
}

TEST(CommitJournalTest, CrcIsCrc32cAndContinues) {
  EXPECT_EQ(server::Crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(server::Crc32c(""), 0u);
  EXPECT_EQ(server::Crc32c("56789", server::Crc32c("1234")), 0xE3069283u);
  // Lengths around the 8-byte steps agree with a byte at a time.
  std::string bytes;
  for (int i = 0; i < 40; ++i) bytes.push_back(static_cast<char>(i * 37 + 1));
  for (std::size_t n = 0; n <= bytes.size(); ++n) {
    std::uint32_t stepwise = 0;
    for (std::size_t k = 0; k < n; ++k) stepwise = server::Crc32c(bytes.substr(k, 1), stepwise);
    EXPECT_EQ(server::Crc32c(bytes.substr(0, n)), stepwise) << n;
  }
}

TEST(CommitJournalTest, CreateRecordsRoundTripAndAreToldApart) {
  server::DocumentRow row;
  row.id = "d9";
  row.name = "caf\xc3\xa9";
  row.owner = "alice";
  row.create_time_ms = 1'700'000'000'000;
  row.update_time_ms = 1'700'000'000'001;
  row.revision = 0;
  row.mesh = "m1";
  row.nodes = 1'000'000;
  row.counts = server::DocumentCounts{1, 2, 3, 4, 5, 6, 7, 8, 9};
  server::RevisionRow first;
  first.author = "alice";
  first.op = first.kind = "import";
  first.summary = "3 nodes";
  first.delta = std::string("\0d", 2);
  const std::string snapshot(100000, '\x7f');
  const std::string bytes = server::EncodeCreateRecord(row, first, snapshot);
  ASSERT_TRUE(server::IsCreateRecord(bytes));
  EXPECT_FALSE(server::IsCreateRecord(server::EncodeCommitRecord(Everything())));
  EXPECT_EQ(server::DecodeCommitRecord(bytes).status().code(), StatusCode::kDataLoss);
  auto back = server::DecodeCreateRecord(bytes);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->row.id, row.id);
  EXPECT_EQ(back->row.name, row.name);
  EXPECT_EQ(back->row.owner, row.owner);
  EXPECT_EQ(back->row.create_time_ms, row.create_time_ms);
  EXPECT_EQ(back->row.update_time_ms, row.update_time_ms);
  EXPECT_EQ(back->row.mesh, row.mesh);
  EXPECT_EQ(back->row.nodes, row.nodes);
  EXPECT_TRUE(back->row.counts == row.counts);
  EXPECT_EQ(back->first.summary, first.summary);
  EXPECT_EQ(back->first.delta, first.delta);
  EXPECT_EQ(back->snapshot, snapshot);
  for (std::size_t n : {std::size_t{0}, std::size_t{5}, bytes.size() - 1})
    EXPECT_EQ(server::DecodeCreateRecord(bytes.substr(0, n)).status().code(),
              StatusCode::kDataLoss);
}

std::vector<std::string> Records(const std::vector<CommitJournal::Entry>& entries) {
  std::vector<std::string> out;
  for (const auto& e : entries) out.push_back(std::to_string(e.seq) + ":" + e.record);
  return out;
}

TEST(CommitJournalTest, OpenReturnsTheRecordsAfterTheAppliedOneInOrder) {
  TempDir dir;
  const std::string path = dir.path() + "/j";
  {
    std::vector<CommitJournal::Entry> none;
    auto j = CommitJournal::Open(path, 10, &none);
    ASSERT_TRUE(j.ok()) << j.status().ToString();
    EXPECT_TRUE(none.empty());
    EXPECT_EQ((*j)->next_seq(), 11u);
    std::vector<std::uint64_t> seqs;
    ASSERT_TRUE((*j)->Append({"a", "bb"}, &seqs).ok());
    EXPECT_EQ(seqs, (std::vector<std::uint64_t>{11, 12}));
    ASSERT_TRUE((*j)->Append({"ccc"}, &seqs).ok());
    EXPECT_EQ(seqs, (std::vector<std::uint64_t>{13}));
  }
  for (std::uint64_t applied : {10u, 11u, 13u, 20u}) {
    std::vector<CommitJournal::Entry> got;
    auto j = CommitJournal::Open(path, applied, &got);
    ASSERT_TRUE(j.ok());
    std::vector<std::string> want;
    for (auto [seq, rec] : std::vector<std::pair<int, std::string>>{{11, "a"}, {12, "bb"}, {13, "ccc"}})
      if (static_cast<std::uint64_t>(seq) > applied) want.push_back(std::to_string(seq) + ":" + rec);
    EXPECT_EQ(Records(got), want) << "applied " << applied;
    EXPECT_EQ((*j)->next_seq(), std::max<std::uint64_t>(applied, 13) + 1);
  }
}

std::uintmax_t FileSize(const std::string& path) { return std::filesystem::file_size(path); }

// A crash inside a write leaves part of a frame, or a frame whose bytes are
// not all there: the records before it are kept, the rest is cut off, and the
// journal goes on after them.
TEST(CommitJournalTest, ATornTailIsCutOffAndTheRecordsBeforeItAreKept) {
  TempDir dir;
  const std::string path = dir.path() + "/j";
  std::uintmax_t two_records = 0;
  {
    std::vector<CommitJournal::Entry> none;
    auto j = CommitJournal::Open(path, 0, &none);
    ASSERT_TRUE(j.ok());
    std::vector<std::uint64_t> seqs;
    ASSERT_TRUE((*j)->Append({"first", "second"}, &seqs).ok());
    two_records = (*j)->bytes();
    ASSERT_TRUE((*j)->Append({"third record"}, &seqs).ok());
  }
  const std::uintmax_t full = FileSize(path);
  struct Damage {
    const char* name;
    void (*apply)(const std::string& path, std::uintmax_t size);
  };
  const Damage damages[] = {
      {"cut inside the last frame",
       [](const std::string& p, std::uintmax_t size) { std::filesystem::resize_file(p, size - 3); }},
      {"cut inside the last header",
       [](const std::string& p, std::uintmax_t size) { std::filesystem::resize_file(p, size - 17); }},
      {"a flipped byte in the last record",
       [](const std::string& p, std::uintmax_t size) {
         std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
         f.seekp(static_cast<std::streamoff>(size - 2));
         f.put('#');
       }},
      {"zeros after the last frame (a preallocated tail)",
       [](const std::string& p, std::uintmax_t size) {
         std::filesystem::resize_file(p, size + 4096);
       }},
  };
  for (const Damage& d : damages) {
    TempDir copy_dir;
    const std::string copy = copy_dir.path() + "/j";
    std::filesystem::copy_file(path, copy);
    d.apply(copy, full);
    std::vector<CommitJournal::Entry> got;
    auto j = CommitJournal::Open(copy, 0, &got);
    ASSERT_TRUE(j.ok()) << d.name;
    const bool last_lost = std::string(d.name).find("zeros") == std::string::npos;
    std::vector<std::string> want = {"1:first", "2:second"};
    if (!last_lost) want.push_back("3:third record");
    EXPECT_EQ(Records(got), want) << d.name;
    EXPECT_EQ(FileSize(copy), last_lost ? two_records : full) << d.name;
    // Appends go on after what was kept, with the next seq.
    std::vector<std::uint64_t> seqs;
    ASSERT_TRUE((*j)->Append({"after"}, &seqs).ok()) << d.name;
    EXPECT_EQ(seqs, std::vector<std::uint64_t>{last_lost ? 3u : 4u}) << d.name;
    j->reset();
    got.clear();
    ASSERT_TRUE(CommitJournal::Open(copy, 0, &got).ok());
    ASSERT_FALSE(got.empty());
    EXPECT_EQ(got.back().record, "after") << d.name;
  }
}

// A write the file system refuses (here, past the process's file size limit)
// leaves the file as it was and uses no seq; the next append works.
TEST(CommitJournalTest, AFailedAppendChangesNothing) {
  TempDir dir;
  const std::string path = dir.path() + "/j";
  std::vector<CommitJournal::Entry> none;
  auto j = CommitJournal::Open(path, 0, &none);
  ASSERT_TRUE(j.ok());
  std::vector<std::uint64_t> seqs;
  ASSERT_TRUE((*j)->Append({"kept"}, &seqs).ok());
  const std::uint64_t before = (*j)->bytes();

  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto old_handler = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = before + 64;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  Status refused = (*j)->Append({"fits", std::string(4096, 'x')}, &seqs);
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);

  EXPECT_FALSE(refused.ok());
  EXPECT_TRUE(seqs.empty());
  EXPECT_EQ((*j)->bytes(), before);
  EXPECT_EQ(FileSize(path), before);
  ASSERT_TRUE((*j)->Append({"next"}, &seqs).ok());
  EXPECT_EQ(seqs, std::vector<std::uint64_t>{2});
  j->reset();
  std::vector<CommitJournal::Entry> got;
  ASSERT_TRUE(CommitJournal::Open(path, 0, &got).ok());
  EXPECT_EQ(Records(got), (std::vector<std::string>{"1:kept", "2:next"}));
}

CommitRecord Edit(const std::string& doc, std::uint64_t revision) {
  CommitRecord c;
  c.document = doc;
  c.revision.revision = revision;
  c.revision.author = "alice";
  c.revision.time_ms = 1000 + static_cast<std::int64_t>(revision);
  c.revision.op = "move";
  c.revision.kind = "edit";
  c.revision.delta = "delta " + std::to_string(revision);
  c.nodes = revision;
  c.stack_changes = {{server::StackChange::Kind::kPut, "alice", 0, revision,
                      "step " + std::to_string(revision)}};
  c.update_time_ms = c.revision.time_ms;
  return c;
}

// A document created and edited by a process that is then killed (before the
// store wrote them into SQLite: it lets them gather for a while) is there at
// the next open with every acknowledged commit, once each, with their undo
// steps; the journal is emptied; and a torn frame the kill left at the end is
// dropped without loss. A second creation of the same id is refused.
TEST(CommitJournalTest, AcknowledgedCommitsSurviveKillNine) {
  TempDir dir;
  constexpr int kCommits = 300;
  int acks[2];
  ASSERT_EQ(pipe(acks), 0);
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(acks[0]);
    auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
    if (!s.ok()) _exit(2);
    // The document is new in this process too: its creation is journaled.
    server::DocumentRow row;
    row.id = row.name = "d";
    row.owner = "alice";
    server::RevisionRow first;
    first.kind = first.op = "create";
    if (!(*s)->CreateDocument(row, first, std::string(1 << 20, 's')).ok()) _exit(6);
    for (int r = 1; r <= kCommits; ++r) {
      if (!(*s)->Commit(Edit("d", static_cast<std::uint64_t>(r))).ok()) _exit(3);
      char one = 1;
      if (write(acks[1], &one, 1) != 1) _exit(4);
    }
    // Half a frame, as a kill inside a write leaves it.
    std::ofstream(dir.path() + "/skeletonlab.journal", std::ios::app | std::ios::binary)
        << std::string("\x40\0\0\0\x12", 5);
    kill(getpid(), SIGKILL);
    _exit(5);
  }
  close(acks[1]);
  int acknowledged = 0;
  char buf[256];
  for (ssize_t n; (n = read(acks[0], buf, sizeof buf)) > 0;) acknowledged += static_cast<int>(n);
  close(acks[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
  ASSERT_EQ(acknowledged, kCommits);
  // The child was killed within the store's gathering time: most commits
  // were in the journal only.
  EXPECT_GT(FileSize(dir.path() + "/skeletonlab.journal"), 1000u);

  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(FileSize(dir.path() + "/skeletonlab.journal"), 0u);
  auto revs = (*s)->Revisions("d", 1, kCommits + 10);
  ASSERT_TRUE(revs.ok()) << revs.status().ToString();
  ASSERT_EQ(revs->size(), static_cast<std::size_t>(kCommits));
  for (int r = 1; r <= kCommits; ++r)
    EXPECT_EQ(revs->at(r - 1).delta, "delta " + std::to_string(r));
  auto loaded = (*s)->LoadDocument("d");
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->row.revision, static_cast<std::uint64_t>(kCommits));
  EXPECT_EQ(loaded->row.owner, "alice");
  EXPECT_EQ(loaded->snapshot, std::string(1 << 20, 's'));
  ASSERT_EQ(loaded->stacks.size(), 1u);
  EXPECT_EQ(loaded->stacks[0].steps.size(), static_cast<std::size_t>(kCommits));
  // A replayed commit is not replayed again, and the next revision follows.
  ASSERT_TRUE((*s)->Commit(Edit("d", kCommits + 1)).ok());
  server::RevisionRow again_first;
  again_first.kind = again_first.op = "create";
  server::DocumentRow same;
  same.id = same.name = "d";
  same.owner = "bob";
  EXPECT_FALSE((*s)->CreateDocument(same, again_first, "x").ok());
  EXPECT_FALSE((*s)->Commit(Edit("d", kCommits)).ok());
  s->reset();
  auto again = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(again.ok());
  auto all = (*again)->Revisions("d", 0, kCommits + 10);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->size(), static_cast<std::size_t>(kCommits + 2));
}

// Under --sync full every commit goes into SQLite at once (one fsync each):
// nothing waits in the journal.
TEST(CommitJournalTest, SyncFullWritesEachCommitIntoSqliteAtOnce) {
  TempDir dir;
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kFull);
  ASSERT_TRUE(s.ok());
  server::DocumentRow row;
  row.id = row.name = "d";
  row.owner = "alice";
  server::RevisionRow first;
  first.kind = first.op = "create";
  ASSERT_TRUE((*s)->CreateDocument(row, first, "snapshot").ok());
  for (int r = 1; r <= 20; ++r) ASSERT_TRUE((*s)->Commit(Edit("d", r)).ok());
  EXPECT_EQ(FileSize(dir.path() + "/skeletonlab.journal"), 0u);
}

}  // namespace
}  // namespace skeletonlab::testing
