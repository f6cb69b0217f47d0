// Per-user undo history as plain data, and the check that decides whether a
// step can still be reverted.
//
// A step is an edit as it was committed (its effect, with before and after
// values), the revision that committed it, the operation's name and its merge
// key. Each user of a document has an undo stack and a redo stack of steps.
// Everything here is a plain struct so that the server can persist it and give
// it back to Document::RestoreHistory after a restart; the logic that moves
// steps between the stacks lives in Document (document.h).
//
// Reverting a step (undo, or redo of an undo) is allowed when every node and
// link the step touched still holds the values the step left, whoever touched
// it in between (docs/architecture.md, "Undo and conflicts"). FindDifferences
// lists every way the current skeleton departs from that, in O(size of the
// step).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/ids.h"
#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab {

// One undo (or redo) step.
struct HistoryStep {
  // The effect as committed. On the undo stack: the user's edit (several edits
  // composed when merged). On the redo stack: the effect of the undo, that is
  // Inverse of the undone edit; redo commits Inverse of it.
  Edit edit;
  // The revision that committed it: for merged steps the latest one; on the redo
  // stack the revision of the undo.
  std::uint64_t revision = 0;
  // The operation's name ("move", "batch", ...); kept on the redo stack so a
  // client can show "Redo move".
  std::string op;
  // Consecutive commits by the same user with the same non-empty key are one
  // step (one drag). Empty: never merged. Redo steps have none.
  std::string merge_key;
  // The edit is not held in memory (DocumentOptions::max_history_bytes): its
  // owner keeps it elsewhere (the server's store) and gives it back with
  // Document::ReloadTopStep before the step can be reverted. Never the top step
  // of a stack after a commit.
  bool evicted = false;

  friend bool operator==(const HistoryStep&, const HistoryStep&) = default;
};

// One user's history in one document.
struct UserHistory {
  std::deque<HistoryStep> undo;  // oldest first; back() is undone next
  std::deque<HistoryStep> redo;  // back() is redone next
  // The revision of the user's latest commit of any kind (edit, undo, redo);
  // 0 when none. A merge key only merges into the top step when that step is
  // this latest commit (an undo or redo in between ends the drag).
  std::uint64_t last_revision = 0;

  friend bool operator==(const UserHistory&, const UserHistory&) = default;
};

// Who changed a node or a link last, and at which revision.
struct LastChange {
  std::string user;
  std::uint64_t revision = 0;
  friend bool operator==(const LastChange&, const LastChange&) = default;
};

// Everything a Document knows beyond its skeleton and revision: every user's
// stacks, and the last change of every node and link an edit has touched
// (nodes and links nothing touched since import have no record). Sorted by id
// and link when produced by Document::ExportHistory.
struct HistoryData {
  std::map<std::string, UserHistory, std::less<>> users;
  std::vector<std::pair<NodeId, LastChange>> node_changes;
  std::vector<std::pair<Link, LastChange>> link_changes;

  friend bool operator==(const HistoryData&, const HistoryData&) = default;
};

// How a skeleton departs from the values a step left.
enum class DifferenceKind {
  kNodeMissing,   // the step left the node (added, changed, or as the end of a
                  // link it removed and reverting adds back) and it is gone
  kNodeChanged,   // position, radius or flag differ from what the step left
  kNodePresent,   // the step removed the node and it exists again
  kExtraLinks,    // the step added the node; it now has links the step did not
                  // give it, so reverting cannot remove it
  kLinkMissing,   // the step added the link and it is gone
  kLinkPresent,   // the step removed the link and it exists again
  kArticulation,  // reverting would leave the node flagged as an articulation
                  // with a degree other than 2 (its links changed since)
  kOther,         // the revert is not applicable for another reason (detail says why)
};

// "was removed", "was changed", ...: the verb phrase used in messages.
std::string_view DifferenceKindPhrase(DifferenceKind kind);

struct Difference {
  DifferenceKind kind = DifferenceKind::kOther;
  NodeId node{};             // the node; for link kinds the link's smaller end
  std::optional<Link> link;  // set for kLinkMissing and kLinkPresent
  std::string detail;        // for kOther: the reason reported by CheckApplicable

  // The nodes it is about: `node`, and for link kinds both ends.
  std::vector<NodeId> Nodes() const;
  friend bool operator==(const Difference&, const Difference&) = default;
};

// Every difference between `s` and the values `step` left on the nodes and
// links it touched, in the order of the step's lists (added nodes, changed
// nodes, removed nodes, added links, removed links, then flag checks). For a
// well-formed step the list is empty exactly when Inverse(step) applies to `s`;
// a malformed stored step is only caught by CheckApplicable(s, Inverse(step)),
// which Document runs as well (and reports as kOther). Never kOther itself.
// O(size of the step + degrees of the nodes it added).
// REQUIRES: nothing; any step against any skeleton.
std::vector<Difference> FindDifferences(const Skeleton& s, const Edit& step);

}  // namespace skeletonlab
