// The edit: an effect-based delta of a skeleton.
//
// An edit lists the resulting values of every node and link it adds, removes or
// changes, with old values, so that it can be applied without running any edit
// logic and inverted mechanically. One edit is at once the undo record, the
// change-feed message and the persistence record. Operations are pure functions
// that return an edit; only Apply changes a skeleton.
#pragma once

#include <string>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

struct NodeChange {
  Node before;  // the values the edit expects (before.id == after.id)
  Node after;   // the values it leaves
  friend bool operator==(const NodeChange&, const NodeChange&) = default;
};

struct Edit {
  std::vector<Node> added_nodes;         // values after
  std::vector<Node> removed_nodes;       // values before (their links are in removed_links)
  std::vector<NodeChange> changed_nodes;  // value changes: geometry, flags, annotations
  std::vector<Link> added_links;
  std::vector<Link> removed_links;
  // The skeleton's next_id() after the edit; ids never go back, so an edit that
  // consumed ids (even for nodes it later removed) keeps them consumed. 0 when it
  // allocates nothing.
  NodeId next_id{0};

  bool empty() const {
    return added_nodes.empty() && removed_nodes.empty() && changed_nodes.empty() &&
           added_links.empty() && removed_links.empty();
  }
  std::size_t size() const {
    return added_nodes.size() + removed_nodes.size() + changed_nodes.size() +
           added_links.size() + removed_links.size();
  }
  friend bool operator==(const Edit&, const Edit&) = default;
};

// Puts every list in increasing id order and drops changes whose before equals
// their after. Applying the result has the same effect.
void Normalize(Edit* e);

// Whether `e` applies to `s`: removed links exist; removed nodes exist with the
// recorded values and lose all their links; added nodes are absent and have
// valid values; changed nodes hold `before` and get valid values; added links
// join two distinct nodes that exist afterwards and are not linked yet; no entry
// is listed twice; afterwards only joints carry the articulation flag.
// FAILED_PRECONDITION (reason STALE) when the skeleton does not hold the values
// the edit expects, INVALID_ARGUMENT for an edit that is malformed in itself.
// O(size of e).
Status CheckApplicable(const Skeleton& s, const Edit& e);

// Applies `e` to `s` atomically: on any error (see CheckApplicable) nothing is
// changed. O(size of e).
Status Apply(const Edit& e, Skeleton* s);

// RESOURCE_EXHAUSTED (reason IDS_EXHAUSTED, naming the first such node) when
// `e` gives a new node an id at or past kNodeIdLimit, or moves next_id past it
// (ids.h): the refusal of a command on a document that has no ids left.
// RunCommand (doc/batch.h) checks every command's edit with it. It is not part
// of CheckApplicable, so that a stored history from before the limit still
// replays. O(added nodes).
Status CheckIdRoom(const Edit& e);

// FAILED_PRECONDITION (reason NODE_LOCKED, naming the nodes) when `e` removes a
// node that is locked, or changes the position or radius of one (a node whose
// `before` is locked): the refusal of an explicit edit of a locked node.
// Changes of its annotations, flags and links are allowed (unlock is one).
// RunCommand (doc/batch.h) checks every command's edit with it; automatic
// operations avoid locked nodes themselves, so for them it is a safety net.
// O(removed + changed nodes).
Status CheckLocks(const Edit& e);

// The edit that undoes `e`: added and removed swap, before and after swap. The
// inverse keeps next_id: ids are never given back.
Edit Inverse(const Edit& e);

// One edit with the effect of `first` then `second` (for batches). Entries that
// cancel out (a node added then removed, a value changed and changed back) are
// dropped. REQUIRES: `second` applies to the result of `first`.
Edit Compose(const Edit& first, const Edit& second);

// The ids of every node the edit adds, removes or changes, or whose links it
// changes, sorted and unique.
std::vector<NodeId> TouchedNodes(const Edit& e);

// A short summary: "+2 nodes, -1 node, 3 changed, +2 links, -1 link".
std::string Summary(const Edit& e);

}  // namespace skeletonlab
