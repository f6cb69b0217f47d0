// Two users edit one document at random, interleaving edits (some with merge
// keys), undos, redos and selections. After every step: the skeleton is valid,
// every selection holds only existing nodes and links, a user's new edit has
// cleared their redo and only theirs; an undo or redo is allowed exactly when
// the inverse of the step applies, and then its result is what applying the
// inverse gives; a refused one names only nodes that really differ from the
// state the step left, and says who changed them last and when, as an
// independent log of every commit tells.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "doc_test_edits.h"
#include "skeletonlab/doc/document.h"
#include "skeletonlab/graph/validate.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

// Whether node `id` differs between `then` and `now`: presence, values, or
// the set of its neighbours.
bool NodeDiffers(const Skeleton& then, const Skeleton& now, NodeId id) {
  if (then.Contains(id) != now.Contains(id)) return true;
  if (!then.Contains(id)) return false;
  if (!(then.Get(id) == now.Get(id))) return true;
  std::set<NodeId> a(then.Neighbors(id).begin(), then.Neighbors(id).end());
  std::set<NodeId> b(now.Neighbors(id).begin(), now.Neighbors(id).end());
  return a != b;
}

struct Counters {
  int edits = 0, merged = 0, undo_ok = 0, undo_refused = 0, redo_ok = 0, redo_refused = 0;
};

class TwoUsers {
 public:
  explicit TwoUsers(unsigned seed) : rng_(seed), doc_(MakeRandomTree(10, seed)) {
    snapshots_[0] = doc_.skeleton();
  }

  void Run(int steps) {
    const std::string users[2] = {"alice", "bob"};
    for (int i = 0; i < steps && !::testing::Test::HasFatalFailure(); ++i) {
      const std::string& user = users[std::uniform_int_distribution<int>(0, 1)(rng_)];
      const std::string& other = user == users[0] ? users[1] : users[0];
      SCOPED_TRACE("step " + std::to_string(i) + " by " + user);
      int action = std::uniform_int_distribution<int>(0, 99)(rng_);
      if (action < 55) {
        Edit(user, other);
      } else if (action < 80) {
        Revert(user, true);
      } else if (action < 92) {
        Revert(user, false);
      } else {
        Select(user);
      }
      CheckInvariants();
    }
  }

  const Counters& counters() const { return counters_; }

 private:
  void Edit(const std::string& user, const std::string& other) {
    std::string op;
    std::optional<skeletonlab::Edit> e;
    // Often aim at a node of the other user's next undo or redo, so that
    // conflicts are frequent; otherwise any random edit.
    const UserHistory* target = doc_.History(other);
    const std::deque<HistoryStep>* aim = nullptr;
    if (target && std::uniform_int_distribution<int>(0, 2)(rng_) == 0)
      aim = std::uniform_int_distribution<int>(0, 1)(rng_) ? &target->redo : &target->undo;
    if (aim && !aim->empty()) {
      std::vector<NodeId> touched = TouchedNodes(aim->back().edit);
      NodeId n = touched[std::uniform_int_distribution<std::size_t>(0, touched.size() - 1)(rng_)];
      if (doc_.skeleton().Contains(n)) {
        op = "set-radius";
        e = SetRadiusEdit(doc_.skeleton(), n, doc_.skeleton().Get(n).radius * 1.5 + 0.01);
      }
    }
    // Or continue the user's drag: move a node of their top step again.
    const UserHistory* mine = doc_.History(user);
    std::string key;
    if (!e && mine && !mine->undo.empty() && mine->undo.back().merge_key == "drag-" + user &&
        std::uniform_int_distribution<int>(0, 1)(rng_)) {
      std::vector<NodeId> touched = TouchedNodes(mine->undo.back().edit);
      NodeId n = touched.front();
      if (doc_.skeleton().Contains(n)) {
        op = "move";
        e = MoveEdit(doc_.skeleton(), n, Vec3(0.125, 0, 0));
        key = "drag-" + user;
      }
    }
    if (!e) e = RandomEdit(doc_.skeleton(), rng_, &op);
    if (!e) return;
    if (op == "move" && std::uniform_int_distribution<int>(0, 1)(rng_)) key = "drag-" + user;
    const UserHistory* before = doc_.History(user);
    std::size_t steps_before = before ? before->undo.size() : 0;
    const UserHistory* oh = doc_.History(other);
    std::size_t other_redo = oh ? oh->redo.size() : 0;
    StatusOr<std::uint64_t> r = doc_.Commit(user, *e, op, key);
    ASSERT_OK(r);
    Log(user, *e);
    ++counters_.edits;
    const UserHistory* h = doc_.History(user);
    if (!e->empty()) {
      ASSERT_NE(h, nullptr);
      EXPECT_TRUE(h->redo.empty());
      if (!h->undo.empty() && h->undo.size() <= steps_before) ++counters_.merged;
    }
    oh = doc_.History(other);
    EXPECT_EQ(oh ? oh->redo.size() : 0, other_redo);
  }

  void Revert(const std::string& user, bool undo) {
    const UserHistory* h = doc_.History(user);
    const std::deque<HistoryStep>* stack = h ? (undo ? &h->undo : &h->redo) : nullptr;
    const Skeleton before = doc_.skeleton();
    const std::uint64_t revision = doc_.revision();
    if (stack == nullptr || stack->empty()) {
      Status st = ToStatus(undo ? doc_.Undo(user) : doc_.Redo(user));
      EXPECT_EQ(st.reason(), undo ? "NOTHING_TO_UNDO" : "NOTHING_TO_REDO");
      return;
    }
    const HistoryStep step = stack->back();
    const skeletonlab::Edit inverse = Inverse(step.edit);
    const bool applies = CheckApplicable(before, inverse).ok();
    std::vector<Conflict> conflicts = undo ? doc_.UndoConflicts(user) : doc_.RedoConflicts(user);
    StatusOr<Committed> r = undo ? doc_.Undo(user) : doc_.Redo(user);
    EXPECT_EQ(r.ok(), applies) << r.status().ToString();
    EXPECT_EQ(conflicts.empty(), applies);
    if (r.ok()) {
      (undo ? counters_.undo_ok : counters_.redo_ok)++;
      EXPECT_EQ(r->revision, revision + 1);
      EXPECT_EQ(r->edit, inverse);
      Skeleton expected = Applied(before, inverse);
      EXPECT_TRUE(doc_.skeleton() == expected) << Skeleton::Describe(expected, doc_.skeleton());
      Log(user, inverse);
      return;
    }
    (undo ? counters_.undo_refused : counters_.redo_refused)++;
    const Status& st = r.status();
    EXPECT_EQ(st.code(), StatusCode::kFailedPrecondition);
    EXPECT_EQ(st.reason(), undo ? "UNDO_CONFLICT" : "REDO_CONFLICT");
    EXPECT_EQ(doc_.revision(), revision);
    EXPECT_TRUE(doc_.skeleton() == before);
    ASSERT_FALSE(st.nodes().empty());
    // The named nodes really differ from the state the step left.
    auto then = snapshots_.find(step.revision);
    ASSERT_NE(then, snapshots_.end());
    for (NodeId id : st.nodes())
      EXPECT_TRUE(NodeDiffers(then->second, before, id))
          << "node " << ToString(id) << " named but unchanged since revision " << step.revision
          << ": " << st.message();
    // Who changed them last, and when, matches the log.
    std::set<NodeId> named;
    for (const Conflict& c : conflicts) {
      ASSERT_TRUE(c.last_change.has_value()) << c.message;
      named.insert(c.nodes.begin(), c.nodes.end());
      if (c.difference.link) {
        EXPECT_EQ(*c.last_change, link_log_.at(*c.difference.link)) << c.message;
      } else {
        EXPECT_EQ(*c.last_change, node_log_.at(c.difference.node)) << c.message;
      }
      EXPECT_NE(st.message().find(c.message), std::string::npos) << st.message();
    }
    EXPECT_EQ(std::vector<NodeId>(named.begin(), named.end()), st.nodes());
  }

  void Select(const std::string& user) {
    std::vector<NodeId> ids = doc_.skeleton().SortedIds();
    SelectionRequest r;
    r.mode = static_cast<SelectMode>(std::uniform_int_distribution<int>(0, 3)(rng_));
    int what = std::uniform_int_distribution<int>(0, 3)(rng_);
    if (what == 0) {
      r.target = SelectTarget::kAllBranches;
    } else if (what == 1) {
      Status st = ToStatus(doc_.UndoSelection(user));
      if (!st.ok()) {
        EXPECT_EQ(st.reason(), "NOTHING_TO_UNDO") << st.ToString();
      }
      return;
    } else {
      r.target = SelectTarget::kNodes;
      for (int k = 0; k < 4; ++k)
        r.nodes.push_back(ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng_)]);
    }
    ASSERT_OK(doc_.Select(user, r));
  }

  void Log(const std::string& user, const skeletonlab::Edit& e) {
    snapshots_[doc_.revision()] = doc_.skeleton();
    if (e.empty()) return;
    LastChange c{user, doc_.revision()};
    for (NodeId id : TouchedNodes(e)) node_log_[id] = c;
    for (const Link& l : e.added_links) link_log_[l] = c;
    for (const Link& l : e.removed_links) link_log_[l] = c;
  }

  void CheckInvariants() {
    ASSERT_OK(Validate(doc_.skeleton()));
    for (const char* user : {"alice", "bob"}) {
      const Selection* sel = doc_.FindSelection(user);
      if (sel == nullptr) continue;
      for (NodeId id : sel->SortedNodes())
        EXPECT_TRUE(doc_.skeleton().Contains(id))
            << user << " selects removed node " << ToString(id);
      for (const Link& l : sel->SortedBranches())
        EXPECT_TRUE(doc_.skeleton().HasLink(l.a, l.b)) << user << " selects removed link";
    }
  }

  std::mt19937 rng_;
  Document doc_;
  std::unordered_map<std::uint64_t, Skeleton> snapshots_;  // the skeleton at each revision
  std::map<NodeId, LastChange> node_log_;
  std::map<Link, LastChange> link_log_;
  Counters counters_;
};

TEST(TwoUsersRandomTest, InterleavedEditsUndosAndRedosKeepTheRules) {
  Counters total;
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    TwoUsers run(seed);
    run.Run(1500);
    const Counters& c = run.counters();
    total.edits += c.edits;
    total.merged += c.merged;
    total.undo_ok += c.undo_ok;
    total.undo_refused += c.undo_refused;
    total.redo_ok += c.redo_ok;
    total.redo_refused += c.redo_refused;
  }
  // The run exercises every branch of the rule, not only the easy ones.
  EXPECT_GT(total.edits, 1000);
  EXPECT_GT(total.merged, 50);
  EXPECT_GT(total.undo_ok, 300);
  EXPECT_GT(total.undo_refused, 50);
  EXPECT_GT(total.redo_ok, 100);
  EXPECT_GT(total.redo_refused, 10);
  std::printf("edits %d (merged %d), undo %d ok / %d refused, redo %d ok / %d refused\n",
              total.edits, total.merged, total.undo_ok, total.undo_refused, total.redo_ok,
              total.redo_refused);
}

}  // namespace
}  // namespace skeletonlab
