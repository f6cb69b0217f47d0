#include "skeletonlab/graph/skeleton.h"

#include <algorithm>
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

// ---------------------------------------------------------------- Skeleton

Skeleton::Slot& Skeleton::SlotOf(NodeId id) {
  auto it = index_.find(id);
  SKL_CHECK(it != index_.end());
  return slots_[it->second];
}

const Skeleton::Slot& Skeleton::SlotOf(NodeId id) const {
  auto it = index_.find(id);
  SKL_CHECK(it != index_.end());
  return slots_[it->second];
}

const Node* Skeleton::Find(NodeId id) const {
  auto it = index_.find(id);
  return it == index_.end() ? nullptr : &slots_[it->second].node;
}

const Node& Skeleton::Get(NodeId id) const { return SlotOf(id).node; }

std::span<const NodeId> Skeleton::Neighbors(NodeId id) const {
  return SlotOf(id).neighbors.span();
}

bool Skeleton::HasLink(NodeId a, NodeId b) const {
  auto ia = index_.find(a);
  auto ib = index_.find(b);
  if (ia == index_.end() || ib == index_.end()) return false;
  const NeighborList& na = slots_[ia->second].neighbors;
  const NeighborList& nb = slots_[ib->second].neighbors;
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
  index_.reserve(nodes);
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
  index_.emplace(node.id, slot);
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
  auto it = index_.find(id);
  SKL_CHECK(it != index_.end());
  Slot& s = slots_[it->second];
  SKL_CHECK(s.neighbors.size() == 0);
  s.alive = false;
  s.neighbors.clear();
  free_slots_.push_back(it->second);
  index_.erase(it);
}

Status Skeleton::AddLink(NodeId a, NodeId b) {
  if (a == b)
    return Status::InvalidArgument("a link needs two distinct nodes (" + ToString(a) + ")")
        .WithReason("SELF_LINK")
        .WithNodes({a});
  auto ia = index_.find(a);
  auto ib = index_.find(b);
  if (ia == index_.end() || ib == index_.end()) {
    NodeId missing = ia == index_.end() ? a : b;
    return Status::NotFound("node " + ToString(missing) + " does not exist").WithNodes({missing});
  }
  Slot& sa = slots_[ia->second];
  Slot& sb = slots_[ib->second];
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
  auto ia = index_.find(a);
  auto ib = index_.find(b);
  if (ia == index_.end() || ib == index_.end() || !slots_[ia->second].neighbors.erase(b))
    return Status::NotFound("nodes " + ToString(a) + " and " + ToString(b) + " are not linked")
        .WithReason("NOT_LINKED")
        .WithNodes({a, b});
  bool erased = slots_[ib->second].neighbors.erase(a);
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
