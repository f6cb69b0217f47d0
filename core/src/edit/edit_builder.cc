#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/interrupt.h"

#include <algorithm>
#include <unordered_set>

namespace skeletonlab {

bool EditBuilder::Contains(NodeId id) const {
  auto it = over_.find(id);
  if (it != over_.end()) return it->second.node.has_value();
  return base_.Contains(id);
}

const Node& EditBuilder::Get(NodeId id) const {
  auto it = over_.find(id);
  if (it != over_.end()) {
    SKL_CHECK(it->second.node.has_value());
    return *it->second.node;
  }
  return base_.Get(id);
}

std::span<const NodeId> EditBuilder::Neighbors(NodeId id) const {
  auto it = over_.find(id);
  if (it != over_.end()) {
    SKL_CHECK(it->second.node.has_value());
    return it->second.neighbors;
  }
  return base_.Neighbors(id);
}

bool EditBuilder::HasLink(NodeId a, NodeId b) const {
  if (!Contains(a) || !Contains(b)) return false;
  std::span<const NodeId> na = Neighbors(a);
  return std::find(na.begin(), na.end(), b) != na.end();
}

EditBuilder::Entry& EditBuilder::Touch(NodeId id) {
  auto it = over_.find(id);
  if (it != over_.end()) return it->second;
  Entry e;
  SKL_CHECK(base_.Contains(id));
  e.node = base_.Get(id);
  std::span<const NodeId> nb = base_.Neighbors(id);
  e.neighbors.assign(nb.begin(), nb.end());
  return over_.emplace(id, std::move(e)).first->second;
}

NodeId EditBuilder::AddNode(const Vec3& position, double radius, bool articulation,
                            std::uint32_t type) {
  PollInterrupt();
  NodeId id = next_id_;
  if (Value(id) >= kNodeIdLimit) past_id_limit_ = true;
  if (past_id_limit_) {
    // Only on a base from before the limit existed (a stored document whose
    // next id is near 2^64): counting on could wrap onto ids in use, so every
    // id is checked to be free, which keeps the overlay consistent. The edit
    // holds an id past the limit and is refused (CheckIdRoom) before it applies.
    while (Contains(id) || over_.count(id) != 0) id = NodeId{Value(id) + 1};
  }
  next_id_ = NodeId{Value(id) + 1};
  Entry e;
  Node n;
  n.id = id;
  n.position = position;
  n.radius = radius;
  n.articulation = articulation;
  n.type = type;
  e.node = n;
  over_[id] = std::move(e);
  return id;
}

void EditBuilder::SetNode(const Node& node) {
  PollInterrupt();
  Entry& e = Touch(node.id);
  SKL_CHECK(e.node.has_value());
  e.node = node;
}

void EditBuilder::SetPosition(NodeId id, const Vec3& p) {
  PollInterrupt();
  Node n = Get(id);
  n.position = p;
  SetNode(n);
}

void EditBuilder::SetRadius(NodeId id, double r) {
  PollInterrupt();
  Node n = Get(id);
  n.radius = r;
  SetNode(n);
}

void EditBuilder::SetArticulation(NodeId id, bool on) {
  Node n = Get(id);
  n.articulation = on;
  SetNode(n);
}

void EditBuilder::SetType(NodeId id, std::uint32_t type) {
  Node n = Get(id);
  n.type = type;
  SetNode(n);
}

void EditBuilder::AddLink(NodeId a, NodeId b) {
  PollInterrupt();
  SKL_CHECK(a != b && Contains(a) && Contains(b) && !HasLink(a, b));
  Touch(a).neighbors.push_back(b);
  Touch(b).neighbors.push_back(a);
}

void EditBuilder::RemoveLink(NodeId a, NodeId b) {
  PollInterrupt();
  SKL_CHECK(HasLink(a, b));
  auto drop = [](std::vector<NodeId>& v, NodeId x) {
    auto it = std::find(v.begin(), v.end(), x);
    SKL_CHECK(it != v.end());
    *it = v.back();
    v.pop_back();
  };
  drop(Touch(a).neighbors, b);
  drop(Touch(b).neighbors, a);
}

void EditBuilder::RemoveNode(NodeId id) {
  PollInterrupt();
  SKL_CHECK(Contains(id));
  std::vector<NodeId> nb(Neighbors(id).begin(), Neighbors(id).end());
  for (NodeId n : nb) RemoveLink(id, n);
  Entry& e = Touch(id);
  e.node.reset();
  e.neighbors.clear();
}

Edit EditBuilder::Finish() const {
  Edit out;
  std::unordered_set<Link, LinkHash> before_links, after_links;
  for (const auto& [id, e] : over_) {
    const Node* base_node = base_.Find(id);
    std::optional<Node> after = e.node;
    if (after && after->articulation && e.neighbors.size() != 2) after->articulation = false;
    if (!base_node && after) {
      out.added_nodes.push_back(*after);
    } else if (base_node && !after) {
      out.removed_nodes.push_back(*base_node);
    } else if (base_node && after && !(*base_node == *after)) {
      out.changed_nodes.push_back({*base_node, *after});
    }
    if (base_node)
      for (NodeId n : base_.Neighbors(id)) before_links.insert(MakeLink(id, n));
    for (NodeId n : e.neighbors) after_links.insert(MakeLink(id, n));
  }
  for (const Link& l : before_links)
    if (!after_links.count(l)) out.removed_links.push_back(l);
  for (const Link& l : after_links)
    if (!before_links.count(l)) out.added_links.push_back(l);
  if (next_id_ != base_.next_id()) out.next_id = next_id_;
  Normalize(&out);
  return out;
}

}  // namespace skeletonlab
