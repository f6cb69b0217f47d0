#include "skeletonlab/edit/edit.h"

#include <algorithm>
#include <map>
#include <optional>
#include <unordered_map>
#include <unordered_set>

namespace skeletonlab {

namespace {

bool ById(const Node& x, const Node& y) { return x.id < y.id; }

Status Stale(std::string what, std::vector<NodeId> nodes) {
  return Status::FailedPrecondition(std::move(what)).WithReason("STALE").WithNodes(
      std::move(nodes));
}

Status Malformed(std::string what, std::vector<NodeId> nodes) {
  return Status::InvalidArgument("malformed edit: " + std::move(what))
      .WithReason("MALFORMED_EDIT")
      .WithNodes(std::move(nodes));
}

}  // namespace

void Normalize(Edit* e) {
  std::sort(e->added_nodes.begin(), e->added_nodes.end(), ById);
  std::sort(e->removed_nodes.begin(), e->removed_nodes.end(), ById);
  e->changed_nodes.erase(std::remove_if(e->changed_nodes.begin(), e->changed_nodes.end(),
                                        [](const NodeChange& c) { return c.before == c.after; }),
                         e->changed_nodes.end());
  std::sort(e->changed_nodes.begin(), e->changed_nodes.end(),
            [](const NodeChange& x, const NodeChange& y) { return x.before.id < y.before.id; });
  std::sort(e->added_links.begin(), e->added_links.end());
  std::sort(e->removed_links.begin(), e->removed_links.end());
}

Status CheckApplicable(const Skeleton& s, const Edit& e) {
  std::unordered_set<Link, LinkHash> removed_links;
  std::unordered_set<NodeId> removed_nodes, added_nodes, changed_nodes;
  std::unordered_map<NodeId, long> degree_delta;
  removed_links.reserve(e.removed_links.size());

  for (const Link& l : e.removed_links) {
    if (!(l.a < l.b)) return Malformed("link " + ToString(l) + " is not ordered", {l.a, l.b});
    if (!removed_links.insert(l).second)
      return Malformed("link " + ToString(l) + " is removed twice", {l.a, l.b});
    if (!s.HasLink(l.a, l.b))
      return Stale("link " + ToString(l) + " no longer exists", {l.a, l.b});
    --degree_delta[l.a];
    --degree_delta[l.b];
  }
  for (const Node& n : e.removed_nodes) {
    if (!removed_nodes.insert(n.id).second)
      return Malformed("node " + ToString(n.id) + " is removed twice", {n.id});
    const Node* cur = s.Find(n.id);
    if (cur == nullptr) return Stale("node " + ToString(n.id) + " no longer exists", {n.id});
    if (!(*cur == n)) return Stale("node " + ToString(n.id) + " has changed", {n.id});
  }
  for (const Node& n : e.added_nodes) {
    if (removed_nodes.count(n.id))
      return Malformed("node " + ToString(n.id) + " is both removed and added", {n.id});
    if (!added_nodes.insert(n.id).second)
      return Malformed("node " + ToString(n.id) + " is added twice", {n.id});
    if (s.Contains(n.id)) return Stale("node " + ToString(n.id) + " already exists", {n.id});
    SKL_RETURN_IF_ERROR(ValidateNodeValues(n));
  }
  for (const NodeChange& c : e.changed_nodes) {
    NodeId id = c.before.id;
    if (c.after.id != id) return Malformed("a change renames node " + ToString(id), {id});
    if (removed_nodes.count(id) || added_nodes.count(id))
      return Malformed("node " + ToString(id) + " is changed and added or removed", {id});
    if (!changed_nodes.insert(id).second)
      return Malformed("node " + ToString(id) + " is changed twice", {id});
    const Node* cur = s.Find(id);
    if (cur == nullptr) return Stale("node " + ToString(id) + " no longer exists", {id});
    if (!(*cur == c.before)) return Stale("node " + ToString(id) + " has changed", {id});
    SKL_RETURN_IF_ERROR(ValidateNodeValues(c.after));
  }
  std::unordered_set<Link, LinkHash> added_links;
  auto exists_after = [&](NodeId n) {
    return added_nodes.count(n) || (s.Contains(n) && !removed_nodes.count(n));
  };
  for (const Link& l : e.added_links) {
    if (l.a == l.b) return Malformed("self-link on node " + ToString(l.a), {l.a});
    if (!(l.a < l.b)) return Malformed("link " + ToString(l) + " is not ordered", {l.a, l.b});
    if (!added_links.insert(l).second)
      return Malformed("link " + ToString(l) + " is added twice", {l.a, l.b});
    if (removed_links.count(l))
      return Malformed("link " + ToString(l) + " is both removed and added", {l.a, l.b});
    if (!exists_after(l.a) || !exists_after(l.b)) {
      NodeId missing = exists_after(l.a) ? l.b : l.a;
      return Stale("link " + ToString(l) + " needs node " + ToString(missing) +
                       ", which does not exist",
                   {missing});
    }
    if (s.HasLink(l.a, l.b)) return Stale("link " + ToString(l) + " already exists", {l.a, l.b});
    ++degree_delta[l.a];
    ++degree_delta[l.b];
  }
  // Removed nodes must lose every link; articulations must be joints afterwards.
  auto degree_after = [&](NodeId n) -> long {
    long base = s.Contains(n) && !added_nodes.count(n) ? static_cast<long>(s.Degree(n)) : 0;
    auto it = degree_delta.find(n);
    return base + (it == degree_delta.end() ? 0 : it->second);
  };
  for (const Node& n : e.removed_nodes)
    if (degree_after(n.id) != 0)
      return Stale("node " + ToString(n.id) + " is removed but keeps links", {n.id});
  auto check_flag = [&](NodeId id, bool flag) -> Status {
    if (flag && degree_after(id) != 2)
      return Status::FailedPrecondition("node " + ToString(id) +
                                        " would be an articulation without being a joint")
          .WithReason("NOT_A_JOINT")
          .WithNodes({id});
    return Status::Ok();
  };
  for (const Node& n : e.added_nodes) SKL_RETURN_IF_ERROR(check_flag(n.id, n.articulation));
  for (const NodeChange& c : e.changed_nodes)
    SKL_RETURN_IF_ERROR(check_flag(c.after.id, c.after.articulation));
  for (const auto& [id, delta] : degree_delta) {
    if (delta == 0 || changed_nodes.count(id) || added_nodes.count(id) || removed_nodes.count(id))
      continue;
    const Node* cur = s.Find(id);
    if (cur != nullptr) SKL_RETURN_IF_ERROR(check_flag(id, cur->articulation));
  }
  return Status::Ok();
}

Status Apply(const Edit& e, Skeleton* s) {
  SKL_RETURN_IF_ERROR(CheckApplicable(*s, e));
  for (const Link& l : e.removed_links) SKL_CHECK(s->RemoveLink(l.a, l.b).ok());
  for (const Node& n : e.removed_nodes) s->RemoveNode(n.id);
  for (const Node& n : e.added_nodes) SKL_CHECK(s->AddNode(n).ok());
  for (const NodeChange& c : e.changed_nodes) s->SetNode(c.after);
  for (const Link& l : e.added_links) SKL_CHECK(s->AddLink(l.a, l.b).ok());
  s->ReserveIdsBelow(e.next_id);
  return Status::Ok();
}

Status CheckIdRoom(const Edit& e) {
  for (const Node& n : e.added_nodes) {
    if (Value(n.id) >= kNodeIdLimit)
      return Status::ResourceExhausted("the document has no node ids left: new node " +
                                       ToString(n.id) + " would not be below 2^62 (" +
                                       std::to_string(kNodeIdLimit) + ")")
          .WithReason("IDS_EXHAUSTED")
          .WithNodes({n.id});
  }
  if (Value(e.next_id) > kNodeIdLimit)
    return Status::ResourceExhausted("the document has no node ids left: the next id would be " +
                                     ToString(e.next_id) + ", past 2^62 (" +
                                     std::to_string(kNodeIdLimit) + ")")
        .WithReason("IDS_EXHAUSTED");
  return Status::Ok();
}

Status CheckLocks(const Edit& e) {
  std::vector<NodeId> locked;
  for (const Node& n : e.removed_nodes)
    if (n.locked) locked.push_back(n.id);
  for (const NodeChange& c : e.changed_nodes)
    if (c.before.locked && !c.before.SameGeometry(c.after)) locked.push_back(c.before.id);
  if (locked.empty()) return Status::Ok();
  std::sort(locked.begin(), locked.end());
  std::string list;
  for (std::size_t i = 0; i < locked.size() && i < 10; ++i)
    list += (i ? ", " : "") + ToString(locked[i]);
  if (locked.size() > 10) list += ", ...";
  const bool one = locked.size() == 1;
  return Status::FailedPrecondition(
             std::string(one ? "node " : "nodes ") + list + (one ? " is" : " are") +
             " locked: the edit would move, resize or remove " + (one ? "it" : "them") +
             " (unlock first)")
      .WithReason("NODE_LOCKED")
      .WithNodes(std::move(locked));
}

Edit Inverse(const Edit& e) {
  Edit inv;
  inv.added_nodes = e.removed_nodes;
  inv.removed_nodes = e.added_nodes;
  inv.changed_nodes.reserve(e.changed_nodes.size());
  for (const NodeChange& c : e.changed_nodes) inv.changed_nodes.push_back({c.after, c.before});
  inv.added_links = e.removed_links;
  inv.removed_links = e.added_links;
  inv.next_id = e.next_id;
  return inv;
}

Edit Compose(const Edit& first, const Edit& second) {
  struct NodeTrack {
    std::optional<Node> before, after;
  };
  struct LinkTrack {
    bool before = false, after = false;
  };
  std::unordered_map<NodeId, NodeTrack> nodes;
  std::unordered_map<Link, LinkTrack, LinkHash> links;
  auto put_node = [&](NodeId id, const std::optional<Node>& before,
                      const std::optional<Node>& after) {
    auto [it, inserted] = nodes.try_emplace(id);
    if (inserted) it->second.before = before;
    it->second.after = after;
  };
  auto put_link = [&](const Link& l, bool before, bool after) {
    auto [it, inserted] = links.try_emplace(l);
    if (inserted) it->second.before = before;
    it->second.after = after;
  };
  for (const Edit* e : {&first, &second}) {
    for (const Node& n : e->added_nodes) put_node(n.id, std::nullopt, n);
    for (const Node& n : e->removed_nodes) put_node(n.id, n, std::nullopt);
    for (const NodeChange& c : e->changed_nodes) put_node(c.before.id, c.before, c.after);
    for (const Link& l : e->added_links) put_link(l, false, true);
    for (const Link& l : e->removed_links) put_link(l, true, false);
  }
  Edit out;
  for (const auto& [id, t] : nodes) {
    if (!t.before && t.after) {
      out.added_nodes.push_back(*t.after);
    } else if (t.before && !t.after) {
      out.removed_nodes.push_back(*t.before);
    } else if (t.before && t.after && !(*t.before == *t.after)) {
      out.changed_nodes.push_back({*t.before, *t.after});
    }
  }
  for (const auto& [l, t] : links) {
    if (!t.before && t.after) out.added_links.push_back(l);
    if (t.before && !t.after) out.removed_links.push_back(l);
  }
  out.next_id = std::max(first.next_id, second.next_id);
  Normalize(&out);
  return out;
}

std::vector<NodeId> TouchedNodes(const Edit& e) {
  std::vector<NodeId> ids;
  ids.reserve(e.size() * 2);
  for (const Node& n : e.added_nodes) ids.push_back(n.id);
  for (const Node& n : e.removed_nodes) ids.push_back(n.id);
  for (const NodeChange& c : e.changed_nodes) ids.push_back(c.before.id);
  for (const Link& l : e.added_links) {
    ids.push_back(l.a);
    ids.push_back(l.b);
  }
  for (const Link& l : e.removed_links) {
    ids.push_back(l.a);
    ids.push_back(l.b);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::string Summary(const Edit& e) {
  auto part = [](std::size_t n, const char* sign, const char* what) {
    return std::string(sign) + std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  std::string out;
  auto add = [&](std::string p) {
    if (!out.empty()) out += ", ";
    out += p;
  };
  if (!e.added_nodes.empty()) add(part(e.added_nodes.size(), "+", "node"));
  if (!e.removed_nodes.empty()) add(part(e.removed_nodes.size(), "-", "node"));
  if (!e.changed_nodes.empty()) add(std::to_string(e.changed_nodes.size()) + " changed");
  if (!e.added_links.empty()) add(part(e.added_links.size(), "+", "link"));
  if (!e.removed_links.empty()) add(part(e.removed_links.size(), "-", "link"));
  return out.empty() ? "no change" : out;
}

}  // namespace skeletonlab
