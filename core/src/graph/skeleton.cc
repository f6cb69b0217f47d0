#include "skeletonlab/graph/skeleton.h"

#include <algorithm>
#include <random>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace skeletonlab {

std::string ToString(const Node& n) {
  std::ostringstream os;
  os.precision(17);
  os << "node " << Value(n.id) << " (" << n.position.x() << ", " << n.position.y() << ", "
     << n.position.z() << ") r=" << n.radius << (n.articulation ? " articulation" : "");
  if (n.type != kUndefinedType) os << " type=" << n.type;
  if (!n.tags.empty()) os << " tags=[" << n.tags.Join() << "]";
  if (n.locked) os << " locked";
  return os.str();
}

Status ValidateNodeValues(const Node& n) {
  if (!n.position.allFinite())
    return Status::InvalidArgument("node " + ToString(n.id) + " has a non-finite position")
        .WithReason("NON_FINITE")
        .WithNodes({n.id});
  if (!std::isfinite(n.radius))
    return Status::InvalidArgument("node " + ToString(n.id) + " has a non-finite radius")
        .WithReason("NON_FINITE")
        .WithNodes({n.id});
  if (n.radius < 0)
    return Status::InvalidArgument("node " + ToString(n.id) + " has a negative radius")
        .WithReason("NEGATIVE_RADIUS")
        .WithNodes({n.id});
  if (n.tags.size() > kMaxTagsPerNode)
    return Status::InvalidArgument("node " + ToString(n.id) + " has more than " +
                                   std::to_string(kMaxTagsPerNode) + " tags")
        .WithReason("BAD_TAG")
        .WithNodes({n.id});
  for (const std::string& t : n.tags.items()) {
    Status st = ValidateTag(t);
    if (!st.ok())
      return Status::InvalidArgument("node " + ToString(n.id) + ": " + st.message())
          .WithReason("BAD_TAG")
          .WithNodes({n.id});
  }
  return Status::Ok();
}

Status CheckIdRoom(const Skeleton& s) {
  if (Value(s.next_id()) <= kNodeIdLimit) return Status::Ok();
  return Status::ResourceExhausted("the skeleton's next id " + ToString(s.next_id()) +
                                   " leaves no room for new nodes: ids must stay below 2^62 (" +
                                   std::to_string(kNodeIdLimit) + ")")
      .WithReason("IDS_EXHAUSTED");
}

// ---------------------------------------------------------------- NeighborList

NeighborList::NeighborList(const NeighborList& o) : size_(0), cap_(kInline) { *this = o; }

NeighborList::NeighborList(NeighborList&& o) noexcept : size_(o.size_), cap_(o.cap_) {
  if (o.cap_ > kInline) {
    heap_ = o.heap_;
  } else {
    std::memcpy(inline_, o.inline_, sizeof(inline_));
  }
  o.size_ = 0;
  o.cap_ = kInline;
}

NeighborList& NeighborList::operator=(const NeighborList& o) {
  if (this == &o) return *this;
  clear();
  for (NodeId n : o.span()) push_back(n);
  return *this;
}

NeighborList& NeighborList::operator=(NeighborList&& o) noexcept {
  if (this == &o) return *this;
  if (cap_ > kInline) delete[] heap_;
  size_ = o.size_;
  cap_ = o.cap_;
  if (o.cap_ > kInline) {
    heap_ = o.heap_;
  } else {
    std::memcpy(inline_, o.inline_, sizeof(inline_));
  }
  o.size_ = 0;
  o.cap_ = kInline;
  return *this;
}

NeighborList::~NeighborList() {
  if (cap_ > kInline) delete[] heap_;
}

void NeighborList::push_back(NodeId id) {
  if (size_ == cap_) {
    std::uint32_t new_cap = cap_ * 2;
    NodeId* grown = new NodeId[new_cap];
    std::memcpy(grown, data(), sizeof(NodeId) * size_);
    if (cap_ > kInline) delete[] heap_;
    heap_ = grown;
    cap_ = new_cap;
  }
  mutable_data()[size_++] = id;
}

bool NeighborList::erase(NodeId id) {
  NodeId* d = mutable_data();
  for (std::uint32_t i = 0; i < size_; ++i) {
    if (d[i] == id) {
      d[i] = d[size_ - 1];
      --size_;
      return true;
    }
  }
  return false;
}

bool NeighborList::contains(NodeId id) const {
  const NodeId* d = data();
  for (std::uint32_t i = 0; i < size_; ++i)
    if (d[i] == id) return true;
  return false;
}

void NeighborList::clear() {
  if (cap_ > kInline) delete[] heap_;
  size_ = 0;
  cap_ = kInline;
}

// ---------------------------------------------------------------- SlotIndex

namespace graph_internal {

SlotIndex::SlotIndex() {
  static const std::uint64_t seed = [] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }();
  seed_ = seed;
}

void SlotIndex::Insert(NodeId id, std::uint32_t slot) {
  // At most 70 % full, so that probes stay short.
  if ((size_ + 1) * 10 > entries_.size() * 7) Rehash(std::max<std::size_t>(16, entries_.size() * 2));
  std::size_t i = Home(id);
  while (entries_[i].slot != kEmpty) i = (i + 1) & mask_;
  entries_[i] = {id, slot};
  ++size_;
}

void SlotIndex::Erase(NodeId id) {
  if (entries_.empty()) return;
  std::size_t i = Home(id);
  while (true) {
    if (entries_[i].slot == kEmpty) return;
    if (entries_[i].id == id) break;
    i = (i + 1) & mask_;
  }
  // Backward shift: later entries of the run move up when the hole lies
  // between their home and where they are.
  std::size_t hole = i;
  for (std::size_t j = (hole + 1) & mask_; entries_[j].slot != kEmpty; j = (j + 1) & mask_) {
    std::size_t home = Home(entries_[j].id);
    bool movable = hole <= j ? (home <= hole || home > j) : (home <= hole && home > j);
    if (movable) {
      entries_[hole] = entries_[j];
      hole = j;
    }
  }
  entries_[hole] = Entry{};
  --size_;
}

void SlotIndex::Reserve(std::size_t n) {
  std::size_t capacity = 16;
  while (capacity * 7 < n * 10) capacity *= 2;
  if (capacity > entries_.size()) Rehash(capacity);
}

void SlotIndex::Rehash(std::size_t capacity) {
  std::vector<Entry> old = std::move(entries_);
  entries_.assign(capacity, Entry{});
  mask_ = capacity - 1;
  for (const Entry& e : old) {
    if (e.slot == kEmpty) continue;
    std::size_t i = Home(e.id);
    while (entries_[i].slot != kEmpty) i = (i + 1) & mask_;
    entries_[i] = e;
  }
}

}  // namespace graph_internal

// ---------------------------------------------------------------- Skeleton

Skeleton::Slot& Skeleton::SlotOf(NodeId id) {
  std::uint32_t slot = index_.Find(id);
  SKL_CHECK(slot != graph_internal::SlotIndex::kEmpty);
  return slots_[slot];
}

const Skeleton::Slot& Skeleton::SlotOf(NodeId id) const {
  std::uint32_t slot = index_.Find(id);
  SKL_CHECK(slot != graph_internal::SlotIndex::kEmpty);
  return slots_[slot];
}

const Node* Skeleton::Find(NodeId id) const {
  std::uint32_t slot = index_.Find(id);
  return slot == graph_internal::SlotIndex::kEmpty ? nullptr : &slots_[slot].node;
}

const Node& Skeleton::Get(NodeId id) const { return SlotOf(id).node; }

std::span<const NodeId> Skeleton::Neighbors(NodeId id) const {
  return SlotOf(id).neighbors.span();
}

bool Skeleton::HasLink(NodeId a, NodeId b) const {
  constexpr std::uint32_t kNo = graph_internal::SlotIndex::kEmpty;
  std::uint32_t ia = index_.Find(a), ib = index_.Find(b);
  if (ia == kNo || ib == kNo) return false;
  const NeighborList& na = slots_[ia].neighbors;
  const NeighborList& nb = slots_[ib].neighbors;
  return na.size() <= nb.size() ? na.contains(b) : nb.contains(a);
}

std::vector<NodeId> Skeleton::SortedIds() const {
  std::vector<NodeId> ids;
  ids.reserve(NodeCount());
  ForEachNode([&](const Node& n) { ids.push_back(n.id); });
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<Link> Skeleton::SortedLinks() const {
  std::vector<Link> links;
  links.reserve(LinkCount());
  ForEachLink([&](Link l) { links.push_back(l); });
  std::sort(links.begin(), links.end());
  return links;
}

void Skeleton::Reserve(std::size_t nodes) {
  slots_.reserve(nodes);
  index_.Reserve(nodes);
}

Status Skeleton::AddNode(const Node& node) {
  SKL_RETURN_IF_ERROR(ValidateNodeValues(node));
  if (Contains(node.id))
    return Status::AlreadyExists("node " + ToString(node.id) + " already exists")
        .WithNodes({node.id});
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[slot];
  s.node = node;
  s.neighbors.clear();
  s.alive = true;
  index_.Insert(node.id, slot);
  const std::uint64_t v = Value(node.id);
  ReserveIdsBelow(NodeId{v == std::numeric_limits<std::uint64_t>::max() ? v : v + 1});
  return Status::Ok();
}

NodeId Skeleton::AddNewNode(const Vec3& position, double radius) {
  Node n;
  n.id = next_id_;
  n.position = position;
  n.radius = radius;
  Status s = AddNode(n);
  SKL_CHECK(s.ok());
  return n.id;
}

void Skeleton::SetNode(const Node& node) { SlotOf(node.id).node = node; }

void Skeleton::RemoveNode(NodeId id) {
  std::uint32_t slot = index_.Find(id);
  SKL_CHECK(slot != graph_internal::SlotIndex::kEmpty);
  Slot& s = slots_[slot];
  SKL_CHECK(s.neighbors.size() == 0);
  s.alive = false;
  s.neighbors.clear();
  free_slots_.push_back(slot);
  index_.Erase(id);
}

Status Skeleton::AddLink(NodeId a, NodeId b) {
  if (a == b)
    return Status::InvalidArgument("a link needs two distinct nodes (" + ToString(a) + ")")
        .WithReason("SELF_LINK")
        .WithNodes({a});
  constexpr std::uint32_t kNo = graph_internal::SlotIndex::kEmpty;
  std::uint32_t ia = index_.Find(a), ib = index_.Find(b);
  if (ia == kNo || ib == kNo) {
    NodeId missing = ia == kNo ? a : b;
    return Status::NotFound("node " + ToString(missing) + " does not exist").WithNodes({missing});
  }
  Slot& sa = slots_[ia];
  Slot& sb = slots_[ib];
  if (sa.neighbors.contains(b))
    return Status::AlreadyExists("nodes " + ToString(a) + " and " + ToString(b) +
                                 " are already linked")
        .WithReason("ALREADY_LINKED")
        .WithNodes({a, b});
  sa.neighbors.push_back(b);
  sb.neighbors.push_back(a);
  ++link_count_;
  return Status::Ok();
}

Status Skeleton::RemoveLink(NodeId a, NodeId b) {
  constexpr std::uint32_t kNo = graph_internal::SlotIndex::kEmpty;
  std::uint32_t ia = index_.Find(a), ib = index_.Find(b);
  if (ia == kNo || ib == kNo || !slots_[ia].neighbors.erase(b))
    return Status::NotFound("nodes " + ToString(a) + " and " + ToString(b) + " are not linked")
        .WithReason("NOT_LINKED")
        .WithNodes({a, b});
  bool erased = slots_[ib].neighbors.erase(a);
  SKL_CHECK(erased);
  --link_count_;
  return Status::Ok();
}

bool operator==(const Skeleton& x, const Skeleton& y) {
  if (x.NodeCount() != y.NodeCount() || x.LinkCount() != y.LinkCount()) return false;
  for (const Skeleton::Slot& s : x.slots_) {
    if (!s.alive) continue;
    const Node* other = y.Find(s.node.id);
    if (other == nullptr || !(*other == s.node)) return false;
    std::span<const NodeId> on = y.Neighbors(s.node.id);
    if (on.size() != s.neighbors.size()) return false;
    for (NodeId n : s.neighbors.span())
      if (std::find(on.begin(), on.end(), n) == on.end()) return false;
  }
  return true;
}

std::string Skeleton::Describe(const Skeleton& x, const Skeleton& y) {
  std::ostringstream os;
  int shown = 0;
  os << "left: " << x.NodeCount() << " nodes, " << x.LinkCount() << " links; right: "
     << y.NodeCount() << " nodes, " << y.LinkCount() << " links\n";
  for (NodeId id : x.SortedIds()) {
    if (shown >= 10) break;
    const Node* o = y.Find(id);
    if (o == nullptr) {
      os << "  only left: " << ToString(x.Get(id)) << "\n";
      ++shown;
    } else if (!(*o == x.Get(id))) {
      os << "  differs: " << ToString(x.Get(id)) << " vs " << ToString(*o) << "\n";
      ++shown;
    }
  }
  for (NodeId id : y.SortedIds()) {
    if (shown >= 10) break;
    if (!x.Contains(id)) {
      os << "  only right: " << ToString(y.Get(id)) << "\n";
      ++shown;
    }
  }
  for (Link l : x.SortedLinks()) {
    if (shown >= 20) break;
    if (!y.HasLink(l.a, l.b)) {
      os << "  link only left: " << ToString(l) << "\n";
      ++shown;
    }
  }
  for (Link l : y.SortedLinks()) {
    if (shown >= 20) break;
    if (!x.HasLink(l.a, l.b)) {
      os << "  link only right: " << ToString(l) << "\n";
      ++shown;
    }
  }
  return os.str();
}

}  // namespace skeletonlab
