#include "client/desktop/model/document_mirror.h"

#include <algorithm>
#include <limits>

#include "skeletonlab/v1/catalog.h"
#include "skeletonlab/v1/types.pb.h"

namespace skeletonlab::desktop {

NodeKind KindOf(std::size_t degree, bool articulation) {
  switch (degree) {
    case 0:
      return NodeKind::kIsolated;
    case 1:
      return NodeKind::kLeaf;
    case 2:
      return articulation ? NodeKind::kArticulation : NodeKind::kJoint;
    default:
      return NodeKind::kBranching;
  }
}

const char* KindName(NodeKind kind) {
  switch (kind) {
    case NodeKind::kIsolated:
      return "isolated";
    case NodeKind::kLeaf:
      return "leaf";
    case NodeKind::kJoint:
      return "joint";
    case NodeKind::kBranching:
      return "branching";
    case NodeKind::kArticulation:
      return "articulation";
  }
  return "?";
}

std::string TypeName(std::uint32_t type) {
  const auto* value = v1::NodeType_descriptor()->FindValueByNumber(static_cast<int>(type));
  if (type <= 0x7fffffffu && value) return v1::ValueName(value, ' ');
  return "type " + std::to_string(type);
}

namespace {
const std::vector<std::uint64_t> kNoNeighbors;
const std::vector<std::string> kNoTags;

LinkPair Ordered(std::uint64_t a, std::uint64_t b) {
  return a < b ? LinkPair{a, b} : LinkPair{b, a};
}
}  // namespace

void DocumentMirror::Reset(const client::ReplicaData& data) {
  has_snapshot_ = data.has_snapshot;
  inconsistent_ = false;
  revision_ = data.revision;
  id_ = data.id;
  name_ = data.name;
  mesh_ = data.mesh;

  records_.clear();
  slot_ids_.clear();
  articulation_.clear();
  types_.clear();
  free_slots_.clear();
  by_id_.clear();
  adjacency_.clear();
  link_slots_.clear();
  links_.clear();
  link_index_.clear();
  kinds_ = {};
  tags_.clear();
  type_counts_.clear();
  tag_counts_.clear();
  locked_count_ = 0;

  records_.reserve(data.nodes.size());
  slot_ids_.reserve(data.nodes.size());
  articulation_.reserve(data.nodes.size());
  types_.reserve(data.nodes.size());
  by_id_.reserve(data.nodes.size());
  adjacency_.reserve(data.nodes.size());
  // Slots in id order, so that a document always draws the same way.
  std::vector<std::uint64_t> ids;
  ids.reserve(data.nodes.size());
  for (const auto& [id, n] : data.nodes) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (std::uint64_t id : ids) {
    const client::ReplicaNode& n = data.nodes.at(id);
    std::uint32_t slot = static_cast<std::uint32_t>(records_.size());
    records_.push_back({static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z),
                        static_cast<float>(n.radius), -1.0f});
    slot_ids_.push_back(id);
    articulation_.push_back(n.articulation);
    types_.push_back(0);
    by_id_.emplace(id, slot);
    adjacency_[id];
    SetAnnotations(id, slot, n);
  }
  link_slots_.reserve(data.link_count);
  links_.reserve(data.link_count);
  link_index_.reserve(data.link_count);
  for (const auto& [a, neighbours] : data.adjacency) {
    auto it = by_id_.find(a);
    if (it == by_id_.end()) continue;
    for (std::uint64_t b : neighbours) {
      if (a < b && by_id_.count(b)) AddLinkRecord(a, b);
    }
  }
  for (std::uint64_t id : ids) {
    std::uint32_t slot = by_id_.at(id);
    float kind = static_cast<float>(KindOf(adjacency_[id].size(), articulation_[slot]));
    records_[slot].kind = kind;
    CountKind(kind, +1);
  }
  dirty_ = {};
  dirty_.all = true;
  node_marked_.assign(records_.size(), false);
  link_marked_.assign(links_.size(), false);
}

bool DocumentMirror::Apply(const client::ReplicaEvent& change) {
  if (!has_snapshot_ || change.revision <= revision_) return false;
  // The protocol's order: remove links, remove nodes, add nodes, change nodes,
  // add links. Kinds are refreshed at the end for every node touched.
  std::vector<std::uint64_t> touched;
  for (const LinkPair& l : change.removed_links) {
    if (!RemoveLinkRecord(l.first, l.second)) inconsistent_ = true;
    touched.push_back(l.first);
    touched.push_back(l.second);
  }
  for (std::uint64_t id : change.removed_nodes) {
    if (!by_id_.count(id)) {
      inconsistent_ = true;
      continue;
    }
    RemoveNodeRecord(id);
  }
  for (const auto& [id, n] : change.added_nodes) {
    if (by_id_.count(id)) {
      inconsistent_ = true;
      continue;
    }
    AddNodeRecord(id, n);
    touched.push_back(id);
  }
  for (const auto& [id, n] : change.changed_nodes) {
    auto it = by_id_.find(id);
    if (it == by_id_.end()) {
      inconsistent_ = true;
      continue;
    }
    NodeRecord& r = records_[it->second];
    r.x = static_cast<float>(n.x);
    r.y = static_cast<float>(n.y);
    r.z = static_cast<float>(n.z);
    r.radius = static_cast<float>(n.radius);
    articulation_[it->second] = n.articulation;
    CountAnnotations(id, it->second, -1);
    SetAnnotations(id, it->second, n);
    MarkNode(it->second);
    touched.push_back(id);
  }
  for (const LinkPair& l : change.added_links) {
    if (!AddLinkRecord(l.first, l.second)) inconsistent_ = true;
    touched.push_back(l.first);
    touched.push_back(l.second);
  }
  for (std::uint64_t id : touched) RefreshKind(id);
  revision_ = change.revision;
  return true;
}

std::uint32_t DocumentMirror::Type(std::uint64_t id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? 0 : types_[it->second];
}

bool DocumentMirror::Locked(std::uint64_t id) const {
  auto it = by_id_.find(id);
  return it != by_id_.end() && records_[it->second].locked > 0.5f;
}

const std::vector<std::string>& DocumentMirror::Tags(std::uint64_t id) const {
  auto it = tags_.find(id);
  return it == tags_.end() ? kNoTags : it->second;
}

std::vector<std::uint64_t> DocumentMirror::NodesWithTag(const std::string& tag) const {
  std::vector<std::uint64_t> out;
  for (const auto& [id, tags] : tags_)
    if (std::binary_search(tags.begin(), tags.end(), tag)) out.push_back(id);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint64_t> DocumentMirror::LockedNodes() const {
  std::vector<std::uint64_t> out;
  if (locked_count_ == 0) return out;
  for (const auto& [id, slot] : by_id_)
    if (records_[slot].locked > 0.5f) out.push_back(id);
  std::sort(out.begin(), out.end());
  return out;
}

void DocumentMirror::SetAnnotations(std::uint64_t id, std::uint32_t slot,
                                    const client::ReplicaNode& n) {
  NodeRecord& r = records_[slot];
  r.type = static_cast<float>(n.type);
  r.locked = n.locked ? 1.0f : 0.0f;
  types_[slot] = n.type;
  if (n.tags.empty()) {
    tags_.erase(id);
  } else {
    std::vector<std::string> tags(n.tags.begin(), n.tags.end());
    std::sort(tags.begin(), tags.end());
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    tags_[id] = std::move(tags);
  }
  CountAnnotations(id, slot, +1);
}

void DocumentMirror::CountAnnotations(std::uint64_t id, std::uint32_t slot, int delta) {
  const NodeRecord& r = records_[slot];
  auto bump = [delta](auto& counts, const auto& key) {
    auto it = counts.find(key);
    if (delta > 0) {
      if (it == counts.end()) it = counts.emplace(key, 0).first;
      it->second += static_cast<std::uint64_t>(delta);
    } else if (it != counts.end()) {
      const std::uint64_t down = static_cast<std::uint64_t>(-delta);
      if (it->second <= down)
        counts.erase(it);
      else
        it->second -= down;
    }
  };
  bump(type_counts_, types_[slot]);
  if (r.locked > 0.5f) {
    if (delta > 0)
      locked_count_ += static_cast<std::uint64_t>(delta);
    else
      locked_count_ -= std::min(locked_count_, static_cast<std::uint64_t>(-delta));
  }
  auto t = tags_.find(id);
  if (t != tags_.end())
    for (const std::string& tag : t->second) bump(tag_counts_, tag);
}

std::optional<std::uint32_t> DocumentMirror::SlotOf(std::uint64_t id) const {
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return std::nullopt;
  return it->second;
}

bool DocumentMirror::Articulation(std::uint64_t id) const {
  auto it = by_id_.find(id);
  return it != by_id_.end() && articulation_[it->second];
}

NodeKind DocumentMirror::Kind(std::uint64_t id) const {
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return NodeKind::kIsolated;
  return static_cast<NodeKind>(static_cast<int>(records_[it->second].kind));
}

const std::vector<std::uint64_t>& DocumentMirror::Neighbors(std::uint64_t id) const {
  auto it = adjacency_.find(id);
  return it == adjacency_.end() ? kNoNeighbors : it->second;
}

bool DocumentMirror::Linked(std::uint64_t a, std::uint64_t b) const {
  return link_index_.count(Ordered(a, b)) != 0;
}

std::optional<BranchPath> DocumentMirror::Branch(LinkPair link) const {
  link = Ordered(link.first, link.second);
  if (!link_index_.count(link)) return std::nullopt;
  auto is_joint = [&](std::uint64_t id) { return Neighbors(id).size() == 2; };
  auto next_of = [&](std::uint64_t prev, std::uint64_t cur) {
    const auto& nb = Neighbors(cur);
    return nb[0] == prev ? nb[1] : nb[0];
  };
  BranchPath path;
  const std::size_t limit = by_id_.size() + 1;
  // Forward from a through b while the current node is a joint.
  std::vector<std::uint64_t> forward = {link.first, link.second};
  std::uint64_t prev = link.first, cur = link.second;
  bool closed = false;
  while (is_joint(cur) && forward.size() <= limit) {
    std::uint64_t next = next_of(prev, cur);
    if (next == link.first) {
      closed = true;
      break;
    }
    forward.push_back(next);
    prev = cur;
    cur = next;
  }
  if (closed) {
    path.nodes = forward;
    path.ring = is_joint(link.first);
    path.looping = !path.ring;
    if (path.looping) path.nodes.push_back(link.first);
  } else {
    // Backward from b through a.
    std::vector<std::uint64_t> backward;
    prev = link.second;
    cur = link.first;
    while (is_joint(cur) && backward.size() <= limit) {
      std::uint64_t next = next_of(prev, cur);
      backward.push_back(next);
      prev = cur;
      cur = next;
    }
    path.nodes.assign(backward.rbegin(), backward.rend());
    path.nodes.insert(path.nodes.end(), forward.begin(), forward.end());
    path.looping = path.nodes.size() > 2 && path.nodes.front() == path.nodes.back();
  }
  for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i)
    path.links.push_back(Ordered(path.nodes[i], path.nodes[i + 1]));
  if (path.ring) path.links.push_back(Ordered(path.nodes.back(), path.nodes.front()));
  if (path.looping) path.nodes.pop_back();
  return path;
}

bool DocumentMirror::Bounds(std::array<double, 3>* lo, std::array<double, 3>* hi) const {
  if (by_id_.empty()) return false;
  *lo = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
         std::numeric_limits<double>::max()};
  *hi = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest(),
         std::numeric_limits<double>::lowest()};
  for (const NodeRecord& r : records_) {
    if (r.kind < 0) continue;
    const double p[3] = {r.x, r.y, r.z};
    for (int k = 0; k < 3; ++k) {
      (*lo)[k] = std::min((*lo)[k], p[k] - r.radius);
      (*hi)[k] = std::max((*hi)[k], p[k] + r.radius);
    }
  }
  return true;
}

double DocumentMirror::MeanRadius() const {
  if (by_id_.empty()) return 0;
  double sum = 0;
  for (const NodeRecord& r : records_)
    if (r.kind >= 0) sum += r.radius;
  return sum / static_cast<double>(by_id_.size());
}

DocumentMirror::Dirty DocumentMirror::TakeDirty() {
  Dirty out = std::move(dirty_);
  dirty_ = {};
  if (out.all) {
    node_marked_.assign(records_.size(), false);
    link_marked_.assign(links_.size(), false);
  } else {
    for (std::uint32_t s : out.nodes) node_marked_[s] = false;
    for (std::uint32_t i : out.links)
      if (i < link_marked_.size()) link_marked_[i] = false;
  }
  return out;
}

void DocumentMirror::AddNodeRecord(std::uint64_t id, const client::ReplicaNode& n) {
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
    slot_ids_[slot] = id;
    articulation_[slot] = n.articulation;
  } else {
    slot = static_cast<std::uint32_t>(records_.size());
    records_.push_back({});
    slot_ids_.push_back(id);
    articulation_.push_back(n.articulation);
    types_.push_back(0);
    node_marked_.push_back(false);
  }
  records_[slot] = {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z),
                    static_cast<float>(n.radius), -1.0f};
  by_id_.emplace(id, slot);
  adjacency_[id];
  SetAnnotations(id, slot, n);
  MarkNode(slot);
  // The kind is set by RefreshKind (the caller touches every added node).
}

void DocumentMirror::RemoveNodeRecord(std::uint64_t id) {
  std::uint32_t slot = by_id_.at(id);
  // A node is removed after its links (protocol order); drop any left over.
  std::vector<std::uint64_t> left = adjacency_[id];
  if (!left.empty()) {
    inconsistent_ = true;
    for (std::uint64_t b : left) {
      RemoveLinkRecord(id, b);
      RefreshKind(b);
    }
  }
  CountKind(records_[slot].kind, -1);
  CountAnnotations(id, slot, -1);
  tags_.erase(id);
  records_[slot].kind = -1;
  records_[slot].type = 0;
  records_[slot].locked = 0;
  types_[slot] = 0;
  articulation_[slot] = false;
  by_id_.erase(id);
  adjacency_.erase(id);
  free_slots_.push_back(slot);
  MarkNode(slot);
}

bool DocumentMirror::AddLinkRecord(std::uint64_t a, std::uint64_t b) {
  LinkPair l = Ordered(a, b);
  if (a == b || link_index_.count(l)) return false;
  auto ia = by_id_.find(l.first), ib = by_id_.find(l.second);
  if (ia == by_id_.end() || ib == by_id_.end()) return false;
  std::uint32_t index = static_cast<std::uint32_t>(links_.size());
  links_.push_back(l);
  link_slots_.push_back({ia->second, ib->second});
  link_index_.emplace(l, index);
  adjacency_[l.first].push_back(l.second);
  adjacency_[l.second].push_back(l.first);
  link_marked_.push_back(false);
  MarkLink(index);
  dirty_.link_count_changed = true;
  return true;
}

bool DocumentMirror::RemoveLinkRecord(std::uint64_t a, std::uint64_t b) {
  LinkPair l = Ordered(a, b);
  auto it = link_index_.find(l);
  if (it == link_index_.end()) return false;
  std::uint32_t index = it->second;
  link_index_.erase(it);
  std::uint32_t last = static_cast<std::uint32_t>(links_.size() - 1);
  if (index != last) {
    links_[index] = links_[last];
    link_slots_[index] = link_slots_[last];
    link_index_[links_[index]] = index;
    MarkLink(index);
  }
  links_.pop_back();
  link_slots_.pop_back();
  if (link_marked_.size() > links_.size()) link_marked_.resize(links_.size());
  dirty_.link_count_changed = true;
  auto drop = [&](std::uint64_t from, std::uint64_t to) {
    auto& v = adjacency_[from];
    auto pos = std::find(v.begin(), v.end(), to);
    if (pos != v.end()) {
      *pos = v.back();
      v.pop_back();
    }
  };
  drop(l.first, l.second);
  drop(l.second, l.first);
  return true;
}

void DocumentMirror::RefreshKind(std::uint64_t id) {
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return;
  std::uint32_t slot = it->second;
  float kind = static_cast<float>(KindOf(adjacency_[id].size(), articulation_[slot]));
  if (kind == records_[slot].kind) return;
  CountKind(records_[slot].kind, -1);
  CountKind(kind, +1);
  records_[slot].kind = kind;
  MarkNode(slot);
}

void DocumentMirror::CountKind(float kind, int delta) {
  if (kind < 0) return;
  switch (static_cast<NodeKind>(static_cast<int>(kind))) {
    case NodeKind::kIsolated:
      kinds_.isolated += delta;
      break;
    case NodeKind::kLeaf:
      kinds_.leaf += delta;
      break;
    case NodeKind::kJoint:
      kinds_.joint += delta;
      break;
    case NodeKind::kArticulation:
      // Articulations are joints too (as the server counts them).
      kinds_.joint += delta;
      kinds_.articulation += delta;
      break;
    case NodeKind::kBranching:
      kinds_.branching += delta;
      break;
  }
}

void DocumentMirror::MarkNode(std::uint32_t slot) {
  if (dirty_.all) return;
  if (slot >= node_marked_.size()) node_marked_.resize(records_.size(), false);
  if (node_marked_[slot]) return;
  node_marked_[slot] = true;
  dirty_.nodes.push_back(slot);
}

void DocumentMirror::MarkLink(std::uint32_t index) {
  if (dirty_.all) return;
  if (index >= link_marked_.size()) link_marked_.resize(index + 1, false);
  if (link_marked_[index]) return;
  link_marked_[index] = true;
  dirty_.links.push_back(index);
}

}  // namespace skeletonlab::desktop
