// The skeleton graph: nodes with a position, a ball radius, an articulation
// flag and their annotations (type, tags, lock: graph/annotations.h), joined by
// undirected links.
//
// Lookup by id is O(1) (an open-addressing hash table to a slot), neighbour
// access is O(degree).
// Node ids are stable: the skeleton never renumbers, and `next_id()` only grows,
// so an id given once is never given again (it survives a save and a reload in
// the native format). Slots are an internal detail and may be reused.
//
// Thread-safety: none; a Skeleton is a value. The server serializes access.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "skeletonlab/graph/annotations.h"
#include "skeletonlab/graph/ids.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

using Vec3 = Eigen::Vector3d;

// One node: everything a delta needs to recreate it.
struct Node {
  NodeId id{};
  Vec3 position = Vec3::Zero();
  double radius = 0.0;        // ball radius, model units, >= 0
  bool articulation = false;  // only meaningful (and only allowed) on joints
  bool locked = false;        // explicit edits refused, automatic ones keep it
  std::uint32_t type = kUndefinedType;  // SWC structure type
  TagSet tags;

  friend bool operator==(const Node& x, const Node& y) {
    return x.id == y.id && x.position == y.position && x.radius == y.radius &&
           x.articulation == y.articulation && x.locked == y.locked && x.type == y.type &&
           x.tags == y.tags;
  }
  // Position and radius equal (what a lock keeps).
  bool SameGeometry(const Node& o) const { return position == o.position && radius == o.radius; }
};

// Whether an automatic operation must keep `n` as it is under `p`: locked, or
// of a protected type.
inline bool IsProtected(const Node& n, const Protection& p) {
  return n.locked || p.ProtectsType(n.type);
}

std::string ToString(const Node& n);

// OK when the position is finite, the radius finite and >= 0, and the tags
// valid (ValidateTag, at most kMaxTagsPerNode).
Status ValidateNodeValues(const Node& n);

class Skeleton;
// RESOURCE_EXHAUSTED (reason IDS_EXHAUSTED) when an id of `s` is not below
// kNodeIdLimit or its next_id() is above it (see ids.h): for skeletons that
// come from outside (a file, a request) before they become documents. O(1):
// next_id() is above every id.
Status CheckIdRoom(const Skeleton& s);

// A small vector of neighbour ids with room for two inline (joints, leaves and
// chains never touch the heap).
class NeighborList {
 public:
  NeighborList() = default;
  NeighborList(const NeighborList& o);
  NeighborList(NeighborList&& o) noexcept;
  NeighborList& operator=(const NeighborList& o);
  NeighborList& operator=(NeighborList&& o) noexcept;
  ~NeighborList();

  std::size_t size() const { return size_; }
  const NodeId* data() const { return cap_ > kInline ? heap_ : inline_; }
  std::span<const NodeId> span() const { return {data(), size_}; }
  void push_back(NodeId id);
  // Removes one occurrence of `id`; returns false when absent. Order is not kept.
  bool erase(NodeId id);
  bool contains(NodeId id) const;
  void clear();

 private:
  static constexpr std::uint32_t kInline = 2;
  NodeId* mutable_data() { return cap_ > kInline ? heap_ : inline_; }
  std::uint32_t size_ = 0;
  std::uint32_t cap_ = kInline;
  union {
    NodeId inline_[kInline];
    NodeId* heap_;
  };
};

namespace graph_internal {

// Node id -> slot: open addressing with linear probing in one array (a
// million-node skeleton makes no allocation per node), deletion by backward
// shift (no tombstones). Any 64-bit id is a key; a slot is below 2^32 - 1,
// which marks an empty entry.
class SlotIndex {
 public:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  SlotIndex();
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // The slot of `id`, or kEmpty.
  std::uint32_t Find(NodeId id) const {
    if (entries_.empty()) return kEmpty;
    for (std::size_t i = Home(id);; i = (i + 1) & mask_) {
      const Entry& e = entries_[i];
      if (e.slot == kEmpty) return kEmpty;
      if (e.id == id) return e.slot;
    }
  }
  // REQUIRES: Find(id) == kEmpty, slot != kEmpty.
  void Insert(NodeId id, std::uint32_t slot);
  // Removes `id` when present.
  void Erase(NodeId id);
  // Room for `n` ids without growing.
  void Reserve(std::size_t n);

 private:
  struct Entry {
    NodeId id{0};
    std::uint32_t slot = kEmpty;
  };
  // Ids within 2^20 of each other keep their order (files and documents
  // number nodes densely: neighbours by id are neighbours in the table); the
  // bits above are scrambled with a seed chosen per process, so that no
  // choice of ids makes long probe runs on purpose.
  std::size_t Home(NodeId id) const {
    std::uint64_t x = static_cast<std::uint64_t>(id);
    return static_cast<std::size_t>(x + ((x >> 20) + seed_) * 0x9E3779B97F4A7C15ULL) & mask_;
  }
  void Rehash(std::size_t capacity);
  std::vector<Entry> entries_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
  std::uint64_t seed_;
};

}  // namespace graph_internal

class Skeleton {
 public:
  Skeleton() = default;

  // --- reading -------------------------------------------------------------
  std::size_t NodeCount() const { return index_.size(); }
  std::size_t LinkCount() const { return link_count_; }
  bool empty() const { return index_.empty(); }

  bool Contains(NodeId id) const { return index_.Find(id) != graph_internal::SlotIndex::kEmpty; }
  // nullptr when absent.
  const Node* Find(NodeId id) const;
  // REQUIRES: Contains(id).
  const Node& Get(NodeId id) const;
  // REQUIRES: Contains(id).
  std::span<const NodeId> Neighbors(NodeId id) const;
  // REQUIRES: Contains(id).
  std::size_t Degree(NodeId id) const { return Neighbors(id).size(); }
  // O(min degree). False when either end is absent.
  bool HasLink(NodeId a, NodeId b) const;

  // The id the next new node receives. Only grows.
  NodeId next_id() const { return next_id_; }

  // The comment lines of the file it came from (an SWC header), without their
  // comment marker, joined by '\n'; empty when none. Edits never change it;
  // exports to formats with comments write it back. Not part of operator==.
  const std::string& header() const { return header_; }
  void set_header(std::string header) { header_ = std::move(header); }

  // Calls f(const Node&) for every node, in internal (slot) order.
  template <typename F>
  void ForEachNode(F&& f) const {
    for (const Slot& s : slots_)
      if (s.alive) f(s.node);
  }
  // Calls f(Link) once per link (a < b), in internal order.
  template <typename F>
  void ForEachLink(F&& f) const {
    for (const Slot& s : slots_) {
      if (!s.alive) continue;
      for (NodeId n : s.neighbors.span())
        if (s.node.id < n) f(Link{s.node.id, n});
    }
  }
  // All ids in increasing order. O(n log n).
  std::vector<NodeId> SortedIds() const;
  // All links in increasing order. O(m log m).
  std::vector<Link> SortedLinks() const;

  // --- building and mutating -----------------------------------------------
  // Documents change only through Apply(edit); readers and Apply use these.

  // Adds a node with its own id. Fails (ALREADY_EXISTS) when the id is present,
  // INVALID_ARGUMENT for non-finite values. Raises next_id() past the id (to
  // the largest id, 2^64 - 1, for that id itself: it never wraps to 0). Any id
  // is accepted, so that a stored document past kNodeIdLimit still loads;
  // CheckIdRoom tells whether a skeleton is within it.
  Status AddNode(const Node& node);
  // Adds a node with the next id and returns that id.
  // REQUIRES: values valid (see ValidateNodeValues), next_id() below
  // kNodeIdLimit (a skeleton being built from nothing).
  NodeId AddNewNode(const Vec3& position, double radius);
  // Replaces the node's values (all but the id). REQUIRES: Contains(node.id).
  void SetNode(const Node& node);
  // REQUIRES: Contains(id) and Degree(id) == 0.
  void RemoveNode(NodeId id);
  // Fails for missing ends, self-links and existing links.
  Status AddLink(NodeId a, NodeId b);
  // Fails when the link is absent.
  Status RemoveLink(NodeId a, NodeId b);
  // Raises next_id() to at least `next`; never lowers it.
  void ReserveIdsBelow(NodeId next) {
    if (next > next_id_) next_id_ = next;
  }
  void Reserve(std::size_t nodes);

  // Same nodes (ids and exact values) and same links; next_id() is ignored.
  friend bool operator==(const Skeleton& x, const Skeleton& y);
  // A short human-readable description of the first differences (tests).
  static std::string Describe(const Skeleton& x, const Skeleton& y);

 private:
  struct Slot {
    Node node;
    NeighborList neighbors;
    bool alive = false;
  };
  Slot& SlotOf(NodeId id);
  const Slot& SlotOf(NodeId id) const;

  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_slots_;
  graph_internal::SlotIndex index_;
  std::size_t link_count_ = 0;
  NodeId next_id_{0};
  std::string header_;
};

}  // namespace skeletonlab
