// DocumentMirror: the desktop's copy of one replicated document, laid out for
// drawing and picking. It holds no edit logic: it takes the replica's snapshot
// (Reset) and then every committed change exactly as the server's delta says
// (Apply), and keeps
//   - nodes in slots (a dense array the renderer uploads as a vertex buffer;
//     removed nodes leave a free slot that the next added node reuses),
//   - links as pairs of slots in a dense array (a removed link's slot is filled
//     by the last one), both addressed by id through hash maps,
//   - each node's kind (isolated, leaf, joint, branching, articulation),
//     recomputed only for the nodes whose links or flag a change touched,
//   - each node's annotations: its SWC type and lock (in its slot, for the
//     renderer) and its tags (by id, only for the nodes that have some),
//   - counts per kind, per type and per tag, and the locked nodes' count, and
//   - the slots and link positions changed since the renderer last looked
//     (TakeDirty), so that GPU buffers follow deltas instead of being rebuilt.
// Costs: Reset is O(n); Apply is O(size of the delta); queries by id are O(1);
// Branch() is O(branch length); Bounds() is O(n).
//
// Thread-safety: none; the desktop uses it on the interface thread only.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "client/cpp/replica_state.h"

namespace skeletonlab::desktop {

using client::LinkPair;

// Node kinds as drawn. The numeric values index the renderer's colour table.
enum class NodeKind : std::uint8_t {
  kIsolated = 0,
  kLeaf = 1,
  kJoint = 2,
  kBranching = 3,
  kArticulation = 4,
};
inline constexpr int kNodeKindCount = 5;
// The kind of a node with `degree` links and the articulation flag.
NodeKind KindOf(std::size_t degree, bool articulation);
const char* KindName(NodeKind kind);  // "leaf", ...

// One slot of the node array, exactly as uploaded to the GPU. `kind` is the
// NodeKind value, or -1 for a free slot (drawn nowhere); `type` the node's SWC
// type (Node.type; floats hold every type below 2^24 exactly); `locked` 1 for
// a locked node, else 0.
struct NodeRecord {
  float x = 0, y = 0, z = 0;
  float radius = 0;
  float kind = -1;
  float type = 0;
  float locked = 0;
};
static_assert(sizeof(NodeRecord) == 28);

// SWC structure types (Node.type; names in skeletonlab.v1.NodeType).
inline constexpr std::uint32_t kSomaType = 1;
// "soma", "axon", "basal dendrite", ... for the standard types (0 to 6, from
// the API's NodeType enum); "type N" for the others.
std::string TypeName(std::uint32_t type);

struct LinkPairHash {
  std::size_t operator()(const LinkPair& l) const {
    return std::hash<std::uint64_t>()(l.first * 0x9E3779B97F4A7C15ull ^ l.second);
  }
};

// A branch as docs/architecture.md ("Vocabulary") defines it: a maximal chain
// of links whose interior nodes are all joints (articulations are joints).
struct BranchPath {
  std::vector<std::uint64_t> nodes;  // in chain order; a ring does not repeat its first node
  std::vector<LinkPair> links;       // every link of the branch
  bool ring = false;
  bool looping = false;  // both ends are the same branching node
};

struct KindCountsView {
  std::uint64_t leaf = 0, joint = 0, branching = 0, articulation = 0, isolated = 0;
};

class DocumentMirror {
 public:
  // What changed since the last TakeDirty().
  struct Dirty {
    bool all = false;                  // everything (after a reset or a growth)
    std::vector<std::uint32_t> nodes;  // node slots whose record changed
    std::vector<std::uint32_t> links;  // link positions whose pair changed
    bool link_count_changed = false;
  };

  // Replaces everything with `data` (a snapshot of the replica).
  void Reset(const client::ReplicaData& data);
  // Applies one committed change (a kChange event). Returns false, changing
  // nothing, when the change is not newer than the mirror (already contained in
  // the last snapshot) or there is no snapshot yet. A delta that does not fit
  // (unknown node, duplicate link) is applied as far as it goes and marks the
  // mirror inconsistent(): the owner should reset from the replica.
  bool Apply(const client::ReplicaEvent& change);

  bool has_snapshot() const { return has_snapshot_; }
  bool inconsistent() const { return inconsistent_; }
  std::uint64_t revision() const { return revision_; }
  const std::string& id() const { return id_; }
  const std::string& name() const { return name_; }
  const std::string& mesh() const { return mesh_; }
  void set_mesh(std::string mesh) { mesh_ = std::move(mesh); }

  std::size_t node_count() const { return by_id_.size(); }
  std::size_t link_count() const { return links_.size(); }
  const KindCountsView& kinds() const { return kinds_; }
  // Nodes per type and per tag (only those present), and locked nodes.
  const std::map<std::uint32_t, std::uint64_t>& type_counts() const { return type_counts_; }
  const std::map<std::string, std::uint64_t>& tag_counts() const { return tag_counts_; }
  std::uint64_t locked_count() const { return locked_count_; }

  // Node slots, free ones included (kind -1); slot_ids()[s] is the node id of
  // slot s (meaningless for free slots).
  const std::vector<NodeRecord>& records() const { return records_; }
  const std::vector<std::uint64_t>& slot_ids() const { return slot_ids_; }
  // Links as slot pairs, dense; link_ids()[i] names link i by node ids.
  const std::vector<std::array<std::uint32_t, 2>>& link_slots() const { return link_slots_; }
  const std::vector<LinkPair>& link_ids() const { return links_; }

  bool Has(std::uint64_t id) const { return by_id_.count(id) != 0; }
  std::optional<std::uint32_t> SlotOf(std::uint64_t id) const;
  // REQUIRES: Has(id).
  const NodeRecord& Node(std::uint64_t id) const { return records_[by_id_.at(id)]; }
  bool Articulation(std::uint64_t id) const;
  NodeKind Kind(std::uint64_t id) const;
  // Annotations; an unknown id has type 0, no tags and no lock.
  std::uint32_t Type(std::uint64_t id) const;
  bool Locked(std::uint64_t id) const;
  const std::vector<std::string>& Tags(std::uint64_t id) const;  // sorted
  // The nodes that carry `tag` / that are locked, sorted. O(tagged nodes) /
  // O(n).
  std::vector<std::uint64_t> NodesWithTag(const std::string& tag) const;
  std::vector<std::uint64_t> LockedNodes() const;
  // Neighbours of a node (empty for an unknown id).
  const std::vector<std::uint64_t>& Neighbors(std::uint64_t id) const;
  bool Linked(std::uint64_t a, std::uint64_t b) const;

  // The branch containing link a-b; nullopt when a-b is not a link.
  std::optional<BranchPath> Branch(LinkPair link) const;
  // Axis-aligned bounds of every node's ball; false when there is no node.
  bool Bounds(std::array<double, 3>* lo, std::array<double, 3>* hi) const;
  double MeanRadius() const;

  Dirty TakeDirty();

 private:
  void AddNodeRecord(std::uint64_t id, const client::ReplicaNode& n);
  void RemoveNodeRecord(std::uint64_t id);
  bool AddLinkRecord(std::uint64_t a, std::uint64_t b);
  bool RemoveLinkRecord(std::uint64_t a, std::uint64_t b);
  void RefreshKind(std::uint64_t id);
  void CountKind(float kind, int delta);
  // Writes a node's annotations into its slot and tags and counts them (the
  // caller uncounts the old ones first, and marks the slot).
  void SetAnnotations(std::uint64_t id, std::uint32_t slot, const client::ReplicaNode& n);
  // Adds the node's current annotations to the counts (delta +1) or takes
  // them out (-1).
  void CountAnnotations(std::uint64_t id, std::uint32_t slot, int delta);
  void MarkNode(std::uint32_t slot);
  void MarkLink(std::uint32_t index);

  bool has_snapshot_ = false;
  bool inconsistent_ = false;
  std::uint64_t revision_ = 0;
  std::string id_, name_, mesh_;

  std::vector<NodeRecord> records_;
  std::vector<std::uint64_t> slot_ids_;
  std::vector<bool> articulation_;  // by slot
  std::vector<std::uint32_t> types_;  // by slot (exact; the record's float is for drawing)
  std::vector<std::uint32_t> free_slots_;
  std::unordered_map<std::uint64_t, std::uint32_t> by_id_;
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> adjacency_;

  std::vector<std::array<std::uint32_t, 2>> link_slots_;
  std::vector<LinkPair> links_;
  std::unordered_map<LinkPair, std::uint32_t, LinkPairHash> link_index_;

  KindCountsView kinds_;
  std::unordered_map<std::uint64_t, std::vector<std::string>> tags_;  // nodes with tags
  std::map<std::uint32_t, std::uint64_t> type_counts_;
  std::map<std::string, std::uint64_t> tag_counts_;
  std::uint64_t locked_count_ = 0;

  Dirty dirty_;
  std::vector<bool> node_marked_;  // by slot, while in dirty_.nodes
  std::vector<bool> link_marked_;  // by link position, while in dirty_.links
};

}  // namespace skeletonlab::desktop
