// EditBuilder: how operations compute their edit without touching the skeleton.
//
// It is an overlay over a const Skeleton: reads see the base with every change
// recorded so far, mutations are recorded, and Finish() returns the edit (the
// effect, normalized). It copies nothing up front, so a local operation costs
// only what it touches. Finish() also clears the articulation flag of every node
// the edit leaves with a degree other than 2 (docs/architecture.md,
// "Vocabulary"), so that change is part of the operation's delta.
//
//   EditBuilder b(skeleton);
//   NodeId m = b.AddNode(position, radius);
//   b.RemoveLink(a, c); b.AddLink(a, m); b.AddLink(m, c);
//   return b.Finish();
#pragma once

#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab {

class EditBuilder {
 public:
  explicit EditBuilder(const Skeleton& base) : base_(base), next_id_(base.next_id()) {}

  const Skeleton& base() const { return base_; }

  // --- reads (base plus recorded changes) ---
  bool Contains(NodeId id) const;
  // REQUIRES: Contains(id).
  const Node& Get(NodeId id) const;
  const Node* Find(NodeId id) const { return Contains(id) ? &Get(id) : nullptr; }
  // REQUIRES: Contains(id).
  std::span<const NodeId> Neighbors(NodeId id) const;
  std::size_t Degree(NodeId id) const { return Neighbors(id).size(); }
  bool HasLink(NodeId a, NodeId b) const;
  NodeId next_id() const { return next_id_; }

  // --- mutations; REQUIRES as in Skeleton (checked: a violation is a bug) ---
  // A new node with the next id, no links. Never fails: past kNodeIdLimit (a
  // base whose next id is near 2^64) it still gives a fresh id, and the edit
  // is refused by CheckIdRoom (edit.h) when its command runs.
  // `type` is the new node's SWC type: operations give new nodes the type of
  // the branch they go into (NewNodeType in ops/common.h).
  NodeId AddNode(const Vec3& position, double radius, bool articulation = false,
                 std::uint32_t type = kUndefinedType);
  // Replaces the node's values. REQUIRES: Contains(node.id).
  void SetNode(const Node& node);
  void SetPosition(NodeId id, const Vec3& p);
  void SetRadius(NodeId id, double r);
  void SetArticulation(NodeId id, bool on);
  void SetType(NodeId id, std::uint32_t type);
  // REQUIRES: both exist, distinct, not linked.
  void AddLink(NodeId a, NodeId b);
  // REQUIRES: linked.
  void RemoveLink(NodeId a, NodeId b);
  // Removes the node and all its links.
  void RemoveNode(NodeId id);

  // The recorded effect relative to the base, normalized, with the flag
  // clearing described above. The builder can keep being used afterwards.
  Edit Finish() const;

 private:
  // Makes `id` overridden (copying its base state) and returns its entry.
  struct Entry {
    std::optional<Node> node;         // nullopt: removed
    std::vector<NodeId> neighbors;    // full list after the changes
  };
  Entry& Touch(NodeId id);

  const Skeleton& base_;
  NodeId next_id_;
  bool past_id_limit_ = false;  // an id at or past kNodeIdLimit was given
  std::unordered_map<NodeId, Entry> over_;
};

}  // namespace skeletonlab
