// One user's selection in one document: a set of nodes and a set of branch
// references, with its own undo and redo (the paper keeps selection in the
// history, section 3).
//
// A request names a mode and a target:
//   mode   kReplace (the addressed set becomes the request's set), kAdd, kRemove,
//          kToggle (symmetric difference);
//   target kNodes (ids), kBranchNodes (the nodes of the given branches), kKind (every
//          node of a kind), kType (every node of an SWC type), kTag (every node
//          carrying a tag), kAllNodes, which address the node set; kBranches
//          (branch references), kAllBranches, which address the branch set; kNone,
//          which empties both sets (the mode is ignored).
// Kinds are those of docs/architecture.md ("Vocabulary"): leaf, joint (every
// node with two links, flagged or not, as topology.h's CountKinds counts them),
// branching, articulation (a flagged joint), isolated.
//
// A branch is in the branch set when any one of its links is (a link names its
// branch); kBranches stores the branch's own reference (Branch::Reference), and
// removing or toggling a branch off removes every stored link of it.
//
// Every request that changes something is one selection step; a request that
// changes nothing records none. A new step clears the redo stack. After an edit,
// Prune drops the nodes and links the edit removed (O(size of the edit));
// undo and redo of selection steps skip nodes and links that no longer exist.
//
// Errors: NOT_FOUND (reason UNKNOWN_NODE) naming every unknown id of a request;
// NOT_FOUND (reason UNKNOWN_BRANCH) naming both ends of every branch reference
// that is not a link; FAILED_PRECONDITION (NOTHING_TO_UNDO / NOTHING_TO_REDO)
// for an empty stack. A refused request changes nothing.
//
// Costs: requests by ids O(ids) (kReplace also O(current set)); by branch
// O(branch length); kKind, kAllNodes and kAllBranches are whole-skeleton
// passes, O(n) (kAllBranches O(n + m log m)); undo, redo O(size of the step).
//
// REQUIRES: every call that takes a skeleton gets the document's current one
// (Document does this); requests themselves are checked.
//
// Thread-safety: none; the owning Document is serialized by the server.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_set>
#include <vector>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/ids.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

enum class SelectMode { kReplace, kAdd, kRemove, kToggle };
// kType: every node of one SWC type; kTag: every node carrying one tag.
enum class SelectTarget {
  kNodes,
  kBranchNodes,
  kKind,
  kAllNodes,
  kBranches,
  kAllBranches,
  kNone,
  kType,
  kTag
};
enum class SelectKind { kLeaf, kJoint, kBranching, kArticulation, kIsolated };

struct SelectionRequest {
  SelectMode mode = SelectMode::kReplace;
  SelectTarget target = SelectTarget::kNodes;
  std::vector<NodeId> nodes;            // kNodes (duplicates are harmless)
  std::vector<Link> branches;           // kBranchNodes, kBranches: any link of each branch
  SelectKind kind = SelectKind::kLeaf;  // kKind
  std::uint32_t type = 0;               // kType
  std::string tag;                      // kTag
};

// The change one request (or one undo or redo) made, each list sorted.
struct SelectionStep {
  std::vector<NodeId> added_nodes, removed_nodes;
  std::vector<Link> added_branches, removed_branches;

  bool empty() const {
    return added_nodes.empty() && removed_nodes.empty() && added_branches.empty() &&
           removed_branches.empty();
  }
  friend bool operator==(const SelectionStep&, const SelectionStep&) = default;
};

// A selection as plain data, for persistence (sets sorted).
struct SelectionData {
  std::vector<NodeId> nodes;
  std::vector<Link> branches;
  std::deque<SelectionStep> undo;  // oldest first
  std::deque<SelectionStep> redo;  // back() is redone next
  friend bool operator==(const SelectionData&, const SelectionData&) = default;
};

class Selection {
 public:
  // `max_steps`: the depth of each of the undo and redo stacks (oldest steps
  // are dropped first); at least 1.
  explicit Selection(std::size_t max_steps = 1000) : max_steps_(max_steps ? max_steps : 1) {}

  // Applies `request` against `s` and records it as one step. Returns the
  // change (empty when nothing changed).
  StatusOr<SelectionStep> Apply(const Skeleton& s, const SelectionRequest& request);
  // Reverts the latest step, skipping nodes and links `s` no longer has;
  // returns the change the undo made.
  StatusOr<SelectionStep> Undo(const Skeleton& s);
  StatusOr<SelectionStep> Redo(const Skeleton& s);
  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }

  // Drops the nodes and links `applied` removed. O(size of the edit).
  void Prune(const Edit& applied);

  bool ContainsNode(NodeId id) const { return nodes_.count(id) != 0; }
  bool ContainsBranchLink(const Link& l) const { return branches_.count(l) != 0; }
  std::size_t NodeCount() const { return nodes_.size(); }
  std::size_t BranchCount() const { return branches_.size(); }
  bool empty() const { return nodes_.empty() && branches_.empty(); }
  // Sorted copies. O(k log k).
  std::vector<NodeId> SortedNodes() const;
  std::vector<Link> SortedBranches() const;

  SelectionData ToData() const;
  // Rebuilds a selection from stored data. Nodes and links `s` no longer has
  // are dropped from the sets (as Prune would have); stacks deeper than
  // `max_steps` keep their newest steps.
  static Selection FromData(const Skeleton& s, const SelectionData& data,
                            std::size_t max_steps = 1000);

 private:
  void Record(SelectionStep step);

  std::unordered_set<NodeId> nodes_;
  std::unordered_set<Link, LinkHash> branches_;
  std::deque<SelectionStep> undo_, redo_;
  std::size_t max_steps_;
};

}  // namespace skeletonlab
