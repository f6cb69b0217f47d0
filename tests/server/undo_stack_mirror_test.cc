// The stored undo stacks (server/undo_stack_mirror.h) against a model of the
// store's stack rows: one row per step, undo and redo moving the top rows, a
// merge rewriting its row, a full stack's oldest rows going stale and then in
// bulk, an evicted step read back from its row, and every state coming back
// the same from the rows (as a restart loads them).
#include "undo_stack_mirror.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "skeletonlab/doc/document.h"
#include "skeletonlab/edit/edit_builder.h"
#include "store/record_codec.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab::testing {
namespace {

using server::StackChange;
using server::StoredStack;
using server::UndoStackMirror;

constexpr NodeId N(std::uint64_t v) { return NodeId{v}; }

Edit MoveBy(const Skeleton& s, NodeId id, const Vec3& d) {
  EditBuilder b(s);
  b.SetPosition(id, b.Get(id).position + d);
  return b.Finish();
}

// The stack rows of one document as the store keeps them (the SQLite store's
// stacks table and its statements for each StackChange).
class StoredRows {
 public:
  void Apply(const std::vector<StackChange>& changes) {
    for (const StackChange& c : changes) {
      switch (c.kind) {
        case StackChange::Kind::kPut:
          rows_[{c.user, c.stack, c.seq}] = c.step;
          break;
        case StackChange::Kind::kDelete:
          rows_.erase({c.user, c.stack, c.seq});
          break;
        case StackChange::Kind::kDeleteThrough:
        case StackChange::Kind::kClear:
          for (auto it = rows_.begin(); it != rows_.end();) {
            const auto& [user, stack, seq] = it->first;
            bool gone = user == c.user && stack == c.stack &&
                        (c.kind == StackChange::Kind::kClear || seq <= c.seq);
            it = gone ? rows_.erase(it) : std::next(it);
          }
          break;
      }
    }
  }
  // As Store::LoadDocument gives them: by user, stack and seq.
  std::vector<StoredStack> Load() const {
    std::vector<StoredStack> out;
    for (const auto& [key, blob] : rows_) {
      const auto& [user, stack, seq] = key;
      if (out.empty() || out.back().user != user || out.back().stack != stack)
        out.push_back({user, stack, {}});
      out.back().steps.emplace_back(seq, blob);
    }
    return out;
  }
  const std::string* Find(const std::string& user, int stack, std::uint64_t seq) const {
    auto it = rows_.find({user, stack, seq});
    return it == rows_.end() ? nullptr : &it->second;
  }
  std::size_t size() const { return rows_.size(); }
  std::uint64_t max_seq() const {
    std::uint64_t m = 0;
    for (const auto& [key, blob] : rows_) m = std::max(m, std::get<2>(key));
    return m;
  }

 private:
  std::map<std::tuple<std::string, int, std::uint64_t>, std::string> rows_;
};

// A document with its mirror and stored rows, committing the way the server
// does: the changes computed, written, then adopted and executed.
struct Mirrored {
  explicit Mirrored(Skeleton s, DocumentOptions o = {}) : options(o), doc(std::move(s), 0, o) {}

  Status Run(StatusOr<PreparedCommit> p) {
    SKL_RETURN_IF_ERROR(p.status());
    changes.clear();
    UndoStackMirror::Pending pending = mirror.Mirror(*p, server::DeltaBlob(p->edit), &changes);
    store.Apply(changes);
    mirror.Adopt(std::move(pending));
    doc.Execute(std::move(p).value());
    return Status::Ok();
  }
  Status Commit(const std::string& user, const Edit& edit, const std::string& key = {}) {
    return Run(doc.PrepareCommit(user, edit, "move", key));
  }
  Status Undo(const std::string& user) {
    SKL_RETURN_IF_ERROR(ReloadTop(user, 0));
    return Run(doc.PrepareUndo(user));
  }
  Status Redo(const std::string& user) {
    SKL_RETURN_IF_ERROR(ReloadTop(user, 1));
    return Run(doc.PrepareRedo(user));
  }
  // A top step whose edit memory dropped comes back from its row.
  Status ReloadTop(const std::string& user, int stack) {
    if (!doc.TopStepEvicted(user, stack)) return Status::Ok();
    ++reloads;
    std::optional<std::uint64_t> seq = mirror.TopSeq(user, stack);
    if (!seq) return Status(StatusCode::kDataLoss, "no row for the top step");
    const std::string* blob = store.Find(user, stack, *seq);
    if (blob == nullptr) return Status(StatusCode::kDataLoss, "the top step's row is gone");
    SKL_ASSIGN_OR_RETURN(HistoryStep step, server::ParseStep(*blob));
    return doc.ReloadTopStep(user, stack, std::move(step.edit));
  }
  // The step stored in the top row of a stack.
  HistoryStep StoredTop(const std::string& user, int stack) const {
    std::optional<std::uint64_t> seq = mirror.TopSeq(user, stack);
    EXPECT_TRUE(seq.has_value());
    if (!seq) return {};
    const std::string* blob = store.Find(user, stack, *seq);
    EXPECT_NE(blob, nullptr);
    if (blob == nullptr) return {};
    StatusOr<HistoryStep> step = server::ParseStep(*blob);
    EXPECT_OK(step);
    return step.ok() ? *step : HistoryStep{};
  }
  // What a restart builds from the rows (the skeleton and records come from
  // the snapshot and revisions).
  void Reload(Document* d, UndoStackMirror* m) const {
    *d = Document(doc.skeleton(), doc.revision(), options);
    HistoryData data = doc.ExportChangeRecords();
    ASSERT_OK(m->Load(store.Load(), &data));
    ASSERT_OK(d->RestoreHistory(std::move(data)));
    m->MarkStale(*d);
  }

  DocumentOptions options;
  Document doc;
  UndoStackMirror mirror;
  StoredRows store;
  std::vector<StackChange> changes;  // the last commit's
  int reloads = 0;
};

std::vector<StackChange::Kind> Kinds(const std::vector<StackChange>& changes) {
  std::vector<StackChange::Kind> out;
  for (const StackChange& c : changes) out.push_back(c.kind);
  return out;
}

// (A user whose stacks are both empty has no rows, so may have no history
// after a restart.)
void ExpectSameStacks(const Document& a, const Document& b, const std::string& user) {
  const UserHistory none;
  const UserHistory* ha = a.History(user);
  const UserHistory* hb = b.History(user);
  EXPECT_EQ((ha ? ha : &none)->undo, (hb ? hb : &none)->undo) << user;
  EXPECT_EQ((ha ? ha : &none)->redo, (hb ? hb : &none)->redo) << user;
}

void ExpectSameRows(const UndoStackMirror& a, const UndoStackMirror& b, const std::string& user) {
  for (int stack : {0, 1}) {
    EXPECT_EQ(a.LiveSeqs(user, stack), b.LiveSeqs(user, stack)) << user << " " << stack;
    EXPECT_EQ(a.StaleRows(user, stack), b.StaleRows(user, stack)) << user << " " << stack;
    EXPECT_EQ(a.TopSeq(user, stack), b.TopSeq(user, stack)) << user << " " << stack;
  }
}

TEST(StoredStackMirrorTest, EachPushIsOneRowAndUndoRedoMoveTheTopRow) {
  Mirrored m(MakeChain(6));
  for (int i = 1; i <= 3; ++i)
    ASSERT_OK(m.Commit("alice", MoveBy(m.doc.skeleton(), N(i), Vec3(0, 1, 0))));
  EXPECT_EQ(m.mirror.LiveSeqs("alice", 0), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_TRUE(m.mirror.LiveSeqs("alice", 1).empty());
  EXPECT_EQ(m.store.size(), 3u);
  EXPECT_EQ(m.StoredTop("alice", 0), m.doc.History("alice")->undo.back());
  EXPECT_EQ(m.mirror.next_seq(), 4u);

  // Undo: the undo stack's top row goes, the redo stack gets a row.
  ASSERT_OK(m.Undo("alice"));
  EXPECT_EQ(Kinds(m.changes),
            (std::vector<StackChange::Kind>{StackChange::Kind::kDelete, StackChange::Kind::kPut}));
  EXPECT_EQ(m.changes[0].stack, 0);
  EXPECT_EQ(m.changes[0].seq, 3u);
  EXPECT_EQ(m.changes[1].stack, 1);
  EXPECT_EQ(m.mirror.LiveSeqs("alice", 0), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(m.mirror.LiveSeqs("alice", 1), (std::vector<std::uint64_t>{4}));
  EXPECT_EQ(m.StoredTop("alice", 1), m.doc.History("alice")->redo.back());

  // Redo: back the other way, in a new row.
  ASSERT_OK(m.Redo("alice"));
  EXPECT_EQ(m.mirror.LiveSeqs("alice", 0), (std::vector<std::uint64_t>{1, 2, 5}));
  EXPECT_TRUE(m.mirror.LiveSeqs("alice", 1).empty());
  EXPECT_EQ(m.StoredTop("alice", 0), m.doc.History("alice")->undo.back());
  EXPECT_EQ(m.store.size(), 3u);

  // A new edit after an undo clears the redo rows.
  ASSERT_OK(m.Undo("alice"));
  ASSERT_OK(m.Commit("alice", MoveBy(m.doc.skeleton(), N(4), Vec3(0, 0, 1))));
  EXPECT_EQ(Kinds(m.changes),
            (std::vector<StackChange::Kind>{StackChange::Kind::kPut, StackChange::Kind::kClear}));
  EXPECT_EQ(m.changes[1].stack, 1);
  EXPECT_TRUE(m.mirror.LiveSeqs("alice", 1).empty());
  EXPECT_EQ(m.store.size(), 3u);

  // Another user's stacks are rows of their own.
  ASSERT_OK(m.Commit("bob", MoveBy(m.doc.skeleton(), N(5), Vec3(0, 0, 1))));
  ASSERT_EQ(m.changes.size(), 1u);
  EXPECT_EQ(m.changes[0].user, "bob");
  EXPECT_EQ(m.mirror.LiveSeqs("alice", 0), (std::vector<std::uint64_t>{1, 2, 7}));
  EXPECT_EQ(m.mirror.LiveSeqs("bob", 0), (std::vector<std::uint64_t>{8}));
}

TEST(StoredStackMirrorTest, AMergeRewritesTheTopRowAndADragBackToItsStartDeletesIt) {
  Mirrored m(MakeChain(4));
  ASSERT_OK(m.Commit("carol", MoveBy(m.doc.skeleton(), N(2), Vec3(0, 1, 0)), "drag"));
  ASSERT_OK(m.Commit("carol", MoveBy(m.doc.skeleton(), N(2), Vec3(0, 1, 0)), "drag"));
  ASSERT_EQ(m.changes.size(), 1u);
  EXPECT_EQ(m.changes[0].kind, StackChange::Kind::kPut);
  EXPECT_EQ(m.changes[0].seq, 1u) << "the merged step keeps its row";
  EXPECT_EQ(m.mirror.LiveSeqs("carol", 0), (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(m.StoredTop("carol", 0), m.doc.History("carol")->undo.back());
  EXPECT_EQ(m.StoredTop("carol", 0).revision, 2u);

  ASSERT_OK(m.Commit("carol", MoveBy(m.doc.skeleton(), N(2), Vec3(0, -2, 0)), "drag"));
  EXPECT_EQ(Kinds(m.changes), (std::vector<StackChange::Kind>{StackChange::Kind::kDelete}));
  EXPECT_TRUE(m.mirror.LiveSeqs("carol", 0).empty());
  EXPECT_EQ(m.store.size(), 0u);
}

TEST(StoredStackMirrorTest, AFullStackLeavesItsOldestRowsStaleAndDeletesThemInBulk) {
  DocumentOptions o;
  o.max_undo_steps = 2;
  Mirrored m(MakeChain(3), o);
  auto edit = [&](int i) {
    return MoveBy(m.doc.skeleton(), N(static_cast<std::uint64_t>(i % 3)), Vec3(0, 1, 0));
  };
  ASSERT_OK(m.Commit("dan", edit(0)));
  ASSERT_OK(m.Commit("dan", edit(1)));
  for (int i = 2; i < 12; ++i) ASSERT_OK(m.Commit("dan", edit(i)));
  // Ten steps dropped from memory, their rows still stored (no write for them).
  EXPECT_EQ(m.changes.size(), 1u);
  EXPECT_EQ(m.mirror.StaleRows("dan", 0), 10u);
  EXPECT_EQ(m.mirror.LiveSeqs("dan", 0), (std::vector<std::uint64_t>{11, 12}));
  EXPECT_EQ(m.store.size(), 12u);

  // A restart finds the same live rows and stale ones.
  {
    Document doc;
    UndoStackMirror mirror;
    ASSERT_NO_FATAL_FAILURE(m.Reload(&doc, &mirror));
    ExpectSameStacks(m.doc, doc, "dan");
    ExpectSameRows(m.mirror, mirror, "dan");
    EXPECT_EQ(mirror.next_seq(), m.mirror.next_seq());
  }

  // The kStaleRows-th dropped step deletes every stale row at once.
  int i = 12;
  while (m.mirror.StaleRows("dan", 0) + 1 < UndoStackMirror::kStaleRows)
    ASSERT_OK(m.Commit("dan", edit(i++)));
  EXPECT_EQ(m.store.size(), 2 + UndoStackMirror::kStaleRows - 1);
  ASSERT_OK(m.Commit("dan", edit(i++)));
  ASSERT_EQ(Kinds(m.changes), (std::vector<StackChange::Kind>{StackChange::Kind::kDeleteThrough,
                                                              StackChange::Kind::kPut}));
  EXPECT_EQ(m.changes[0].seq, UndoStackMirror::kStaleRows);
  EXPECT_EQ(m.mirror.StaleRows("dan", 0), 0u);
  EXPECT_EQ(m.store.size(), 2u);
  const std::vector<std::uint64_t> live = m.mirror.LiveSeqs("dan", 0);
  ASSERT_EQ(live.size(), 2u);
  EXPECT_NE(m.store.Find("dan", 0, live[0]), nullptr);
  EXPECT_NE(m.store.Find("dan", 0, live[1]), nullptr);
  // And both steps still undo.
  ASSERT_OK(m.Undo("dan"));
  ASSERT_OK(m.Undo("dan"));
  EXPECT_FALSE(m.doc.CanUndo("dan"));
}

TEST(StoredStackMirrorTest, AStepWhoseEditMemoryDroppedIsReadBackFromItsRow) {
  DocumentOptions o;
  o.max_history_bytes = 1;  // only the top of each stack stays in memory
  Mirrored m(MakeChain(8), o);
  const Skeleton original = m.doc.skeleton();
  for (int i = 0; i < 6; ++i)
    ASSERT_OK(m.Commit(
        "erin", MoveBy(m.doc.skeleton(), N(static_cast<std::uint64_t>(i)), Vec3(0, 0, 1 + i))));
  const Skeleton edited = m.doc.skeleton();
  while (m.doc.CanUndo("erin")) ASSERT_OK(m.Undo("erin"));
  EXPECT_EQ(m.doc.skeleton(), original);
  while (m.doc.CanRedo("erin")) ASSERT_OK(m.Redo("erin"));
  EXPECT_EQ(m.doc.skeleton(), edited);
  EXPECT_GE(m.reloads, 10) << "the steps below the tops came back from their rows";
}

TEST(StoredStackMirrorTest, ACommitNotAdoptedLeavesTheRowsAsTheyWere) {
  Mirrored m(MakeChain(4));
  ASSERT_OK(m.Commit("fay", MoveBy(m.doc.skeleton(), N(1), Vec3(0, 1, 0))));
  StatusOr<PreparedCommit> p =
      m.doc.PrepareCommit("fay", MoveBy(m.doc.skeleton(), N(2), Vec3(0, 1, 0)), "move");
  ASSERT_OK(p);
  std::vector<StackChange> first, second;
  m.mirror.Mirror(*p, server::DeltaBlob(p->edit), &first);  // the store refused it
  EXPECT_EQ(m.mirror.LiveSeqs("fay", 0), (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(m.mirror.next_seq(), 2u);
  m.mirror.Mirror(*p, server::DeltaBlob(p->edit), &second);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(first[0].seq, second[0].seq);
  EXPECT_EQ(first[0].step, second[0].step);
}

TEST(StoredStackMirrorTest, EveryStateComesBackTheSameFromTheStoredRows) {
  // (Stacks that never fill: see the next test for full ones.)
  Mirrored m(MakeChain(10));
  const std::vector<std::string> users = {"gus", "hal"};
  std::mt19937 rng(7);
  int undos = 0, redos = 0, merges = 0;
  for (int step = 0; step < 400; ++step) {
    const std::string& user = users[rng() % users.size()];
    switch (rng() % 5) {
      case 0:
        undos += m.Undo(user).ok();
        break;
      case 1:
        redos += m.Redo(user).ok();
        break;
      default: {
        NodeId n = N(rng() % 10);
        std::string key = rng() % 3 == 0 ? "drag-" + user : std::string();
        StatusOr<PreparedCommit> p =
            m.doc.PrepareCommit(user, MoveBy(m.doc.skeleton(), n, Vec3(0, 0, 1)), "move", key);
        ASSERT_OK(p);
        merges += p->merge;
        ASSERT_OK(m.Run(std::move(p)));
      }
    }
    if (step % 20 != 19) continue;
    Document doc;
    UndoStackMirror mirror;
    ASSERT_NO_FATAL_FAILURE(m.Reload(&doc, &mirror));
    std::size_t rows = 0;
    for (const std::string& u : users) {
      ExpectSameStacks(m.doc, doc, u);
      ExpectSameRows(m.mirror, mirror, u);
      for (int stack : {0, 1})
        rows += m.mirror.LiveSeqs(u, stack).size() + m.mirror.StaleRows(u, stack);
    }
    EXPECT_EQ(rows, m.store.size());
    EXPECT_GT(mirror.next_seq(), m.store.max_seq());
    if (::testing::Test::HasFailure()) FAIL() << "after step " << step;
  }
  EXPECT_GT(undos, 20);
  EXPECT_GT(redos, 5);
  EXPECT_GT(merges, 5);
}

// A full stack's dropped steps stay stored as stale rows until kStaleRows of
// them go at once, and a loader keeps the newest max_undo_steps rows of a
// stack; so a stack that shrinks below full must delete its stale rows, or a
// restart would bring dropped steps back (here: one step to undo before the
// restart, and still one after it).
TEST(StoredStackMirrorTest, AStepDroppedFromAFullStackStaysDroppedAcrossARestart) {
  DocumentOptions o;
  o.max_undo_steps = 2;
  Mirrored m(MakeChain(3), o);
  for (std::uint64_t i = 0; i < 3; ++i)
    ASSERT_OK(m.Commit("ivy", MoveBy(m.doc.skeleton(), N(i), Vec3(0, 1, 0))));
  EXPECT_EQ(m.mirror.StaleRows("ivy", 0), 1u);
  ASSERT_OK(m.Undo("ivy"));
  ASSERT_EQ(m.doc.History("ivy")->undo.size(), 1u);
  Document doc;
  UndoStackMirror mirror;
  ASSERT_NO_FATAL_FAILURE(m.Reload(&doc, &mirror));
  ExpectSameStacks(m.doc, doc, "ivy");
  ExpectSameRows(m.mirror, mirror, "ivy");
}

TEST(StoredStackMirrorTest, APushedStepReusesTheCommitsDeltaBytes) {
  const Skeleton s = MakeChain(5);
  EditBuilder b(s);
  NodeId added = b.AddNode(Vec3(9, 9, 9), 0.5);
  b.AddLink(N(4), added);
  b.SetRadius(N(2), 1.5);
  const std::vector<Edit> edits = {Edit{}, MoveBy(s, N(1), Vec3(0.25, -1, 3)), b.Finish()};
  for (const Edit& e : edits) {
    for (const char* key : {"", "drag"}) {
      HistoryStep meta;
      meta.revision = 41;
      meta.op = *key ? "move" : "";
      meta.merge_key = key;
      const std::string blob = server::StepBlob(meta, server::DeltaBlob(e));
      EXPECT_EQ(blob, server::StepBlob(meta, e));
      StatusOr<HistoryStep> back = server::ParseStep(blob);
      ASSERT_OK(back);
      EXPECT_EQ(back->edit, e);
      EXPECT_EQ(back->revision, 41u);
      EXPECT_EQ(back->op, meta.op);
      EXPECT_EQ(back->merge_key, meta.merge_key);
    }
  }
}

}  // namespace
}  // namespace skeletonlab::testing
