#include "skeletonlab/doc/history.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace skeletonlab {

std::string_view DifferenceKindPhrase(DifferenceKind kind) {
  switch (kind) {
    case DifferenceKind::kNodeMissing:
      return "was removed";
    case DifferenceKind::kNodeChanged:
      return "was changed";
    case DifferenceKind::kNodePresent:
      return "was added back";
    case DifferenceKind::kExtraLinks:
      return "was linked to other nodes";
    case DifferenceKind::kLinkMissing:
      return "was removed";
    case DifferenceKind::kLinkPresent:
      return "was added back";
    case DifferenceKind::kArticulation:
      return "had its links changed";
    case DifferenceKind::kOther:
      return "differs";
  }
  return "differs";
}

std::vector<NodeId> Difference::Nodes() const {
  if (link) return {link->a, link->b};
  return {node};
}

std::vector<Difference> FindDifferences(const Skeleton& s, const Edit& step) {
  std::vector<Difference> out;
  auto node_diff = [&](DifferenceKind kind, NodeId id) {
    Difference d;
    d.kind = kind;
    d.node = id;
    out.push_back(std::move(d));
  };
  auto link_diff = [&](DifferenceKind kind, const Link& l) {
    Difference d;
    d.kind = kind;
    d.node = l.a;
    d.link = l;
    out.push_back(std::move(d));
  };

  // Nodes whose values the step recorded; reverting restores or removes them.
  std::unordered_set<NodeId> recorded;
  recorded.reserve(step.added_nodes.size() + step.changed_nodes.size() + step.removed_nodes.size());
  std::unordered_set<NodeId> missing;  // reported as kNodeMissing already
  for (const Node& n : step.added_nodes) {
    recorded.insert(n.id);
    const Node* cur = s.Find(n.id);
    if (cur == nullptr) {
      node_diff(DifferenceKind::kNodeMissing, n.id);
      missing.insert(n.id);
    } else if (!(*cur == n)) {
      node_diff(DifferenceKind::kNodeChanged, n.id);
    }
  }
  for (const NodeChange& c : step.changed_nodes) {
    recorded.insert(c.after.id);
    const Node* cur = s.Find(c.after.id);
    if (cur == nullptr) {
      node_diff(DifferenceKind::kNodeMissing, c.after.id);
      missing.insert(c.after.id);
    } else if (!(*cur == c.after)) {
      node_diff(DifferenceKind::kNodeChanged, c.after.id);
    }
  }
  std::unordered_set<NodeId> removed;
  removed.reserve(step.removed_nodes.size());
  for (const Node& n : step.removed_nodes) {
    recorded.insert(n.id);
    removed.insert(n.id);
    if (s.Contains(n.id)) node_diff(DifferenceKind::kNodePresent, n.id);
  }

  // Degree change the revert would make, counted only over links that are in
  // the state the step left (the others are reported as differences).
  std::unordered_map<NodeId, long> revert_delta;
  std::unordered_set<Link, LinkHash> added_links;
  added_links.reserve(step.added_links.size());
  for (const Link& l : step.added_links) {
    added_links.insert(l);
    if (!s.HasLink(l.a, l.b)) {
      link_diff(DifferenceKind::kLinkMissing, l);
    } else {
      --revert_delta[l.a];
      --revert_delta[l.b];
    }
  }
  for (const Link& l : step.removed_links) {
    if (s.HasLink(l.a, l.b)) {
      link_diff(DifferenceKind::kLinkPresent, l);
      continue;
    }
    // Reverting adds the link back: an end the step did not remove must exist.
    bool ends_ok = true;
    for (NodeId end : {l.a, l.b}) {
      if (removed.count(end) || s.Contains(end)) continue;
      ends_ok = false;
      if (missing.insert(end).second) node_diff(DifferenceKind::kNodeMissing, end);
    }
    if (ends_ok) {
      ++revert_delta[l.a];
      ++revert_delta[l.b];
    }
  }

  // A node the step added is removed by the revert: it must have no links but
  // those the step gave it.
  for (const Node& n : step.added_nodes) {
    if (!s.Contains(n.id)) continue;
    for (NodeId nb : s.Neighbors(n.id)) {
      if (!added_links.count(MakeLink(n.id, nb))) {
        node_diff(DifferenceKind::kExtraLinks, n.id);
        break;
      }
    }
  }

  // Articulation flags after the revert must sit on joints.
  auto degree_after = [&](NodeId id) -> long {
    auto it = revert_delta.find(id);
    return static_cast<long>(s.Degree(id)) + (it == revert_delta.end() ? 0 : it->second);
  };
  std::unordered_set<NodeId> flagged;  // reported as kArticulation
  for (const NodeChange& c : step.changed_nodes) {
    if (!c.before.articulation) continue;
    const Node* cur = s.Find(c.after.id);
    if (cur == nullptr || !(*cur == c.after)) continue;  // reported above
    if (degree_after(c.after.id) != 2) {
      node_diff(DifferenceKind::kArticulation, c.after.id);
      flagged.insert(c.after.id);
    }
  }
  std::vector<NodeId> ends_flagged;
  for (const auto& [id, delta] : revert_delta) {
    if (delta == 0 || recorded.count(id) || flagged.count(id)) continue;
    const Node* cur = s.Find(id);
    if (cur != nullptr && cur->articulation && degree_after(id) != 2) ends_flagged.push_back(id);
  }
  std::sort(ends_flagged.begin(), ends_flagged.end());
  for (NodeId id : ends_flagged) node_diff(DifferenceKind::kArticulation, id);
  return out;
}

}  // namespace skeletonlab
