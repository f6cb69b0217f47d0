#include "skeletonlab/doc/selection.h"

#include <algorithm>
#include <string>

#include "skeletonlab/graph/topology.h"

namespace skeletonlab {

namespace {

std::string JoinIds(const std::vector<NodeId>& ids) {
  std::string out;
  for (NodeId id : ids) {
    if (!out.empty()) out += ", ";
    out += ToString(id);
  }
  return out;
}

void SortStep(SelectionStep* step) {
  std::sort(step->added_nodes.begin(), step->added_nodes.end());
  std::sort(step->removed_nodes.begin(), step->removed_nodes.end());
  std::sort(step->added_branches.begin(), step->added_branches.end());
  std::sort(step->removed_branches.begin(), step->removed_branches.end());
}

bool KindMatches(const Skeleton& s, const Node& n, SelectKind kind) {
  std::size_t degree = s.Degree(n.id);
  switch (kind) {
    case SelectKind::kLeaf:
      return degree == 1;
    case SelectKind::kJoint:
      return degree == 2;
    case SelectKind::kBranching:
      return degree >= 3;
    case SelectKind::kArticulation:
      return degree == 2 && n.articulation;
    case SelectKind::kIsolated:
      return degree == 0;
  }
  return false;
}

Status RequireKnownNodes(const Skeleton& s, const std::vector<NodeId>& ids) {
  std::vector<NodeId> unknown;
  for (NodeId id : ids)
    if (!s.Contains(id)) unknown.push_back(id);
  if (unknown.empty()) return Status::Ok();
  std::sort(unknown.begin(), unknown.end());
  unknown.erase(std::unique(unknown.begin(), unknown.end()), unknown.end());
  return Status::NotFound((unknown.size() == 1 ? "unknown node " : "unknown nodes ") +
                          JoinIds(unknown))
      .WithReason("UNKNOWN_NODE")
      .WithNodes(unknown);
}

// The branches named by `refs`, each once (by reference), or NOT_FOUND naming
// the ends of every reference that is not a link.
StatusOr<std::vector<Branch>> RequireBranches(const Skeleton& s, const std::vector<Link>& refs) {
  std::vector<NodeId> unknown;
  std::string names;
  std::vector<Branch> out;
  std::unordered_set<Link, LinkHash> seen;
  for (const Link& r : refs) {
    // A link of the branch or its two ends (BranchByName).
    StatusOr<Branch> b = s.Contains(r.a) && s.Contains(r.b)
                             ? BranchByName(s, r)
                             : StatusOr<Branch>(Status::NotFound("no such node"));
    if (b.ok()) {
      if (seen.insert(b->Reference()).second) out.push_back(std::move(b).value());
      continue;
    }
    if (b.status().reason() == "AMBIGUOUS_BRANCH") return b.status();
    unknown.push_back(r.a);
    unknown.push_back(r.b);
    if (!names.empty()) names += ", ";
    names += ToString(r.a) + "-" + ToString(r.b);
  }
  if (!unknown.empty()) {
    std::sort(unknown.begin(), unknown.end());
    unknown.erase(std::unique(unknown.begin(), unknown.end()), unknown.end());
    return Status::NotFound("no branch has link " + names + " or ends there")
        .WithReason("UNKNOWN_BRANCH")
        .WithNodes(unknown);
  }
  return out;
}

}  // namespace

StatusOr<SelectionStep> Selection::Apply(const Skeleton& s, const SelectionRequest& request) {
  SelectionStep step;
  const SelectMode mode = request.mode;

  auto apply_nodes = [&](const std::unordered_set<NodeId>& r) {
    switch (mode) {
      case SelectMode::kReplace:
        for (NodeId id : nodes_)
          if (!r.count(id)) step.removed_nodes.push_back(id);
        for (NodeId id : r)
          if (!nodes_.count(id)) step.added_nodes.push_back(id);
        break;
      case SelectMode::kAdd:
        for (NodeId id : r)
          if (!nodes_.count(id)) step.added_nodes.push_back(id);
        break;
      case SelectMode::kRemove:
        for (NodeId id : r)
          if (nodes_.count(id)) step.removed_nodes.push_back(id);
        break;
      case SelectMode::kToggle:
        for (NodeId id : r)
          (nodes_.count(id) ? step.removed_nodes : step.added_nodes).push_back(id);
        break;
    }
    for (NodeId id : step.removed_nodes) nodes_.erase(id);
    for (NodeId id : step.added_nodes) nodes_.insert(id);
  };

  auto apply_branches = [&](const std::vector<Branch>& bs) {
    // Links of each requested branch already in the set.
    std::unordered_set<Link, LinkHash> keep;
    for (const Branch& b : bs) {
      std::vector<Link> stored;
      for (std::size_t i = 0; i + 1 < b.nodes.size(); ++i) {
        Link l = MakeLink(b.nodes[i], b.nodes[i + 1]);
        if (branches_.count(l)) stored.push_back(l);
      }
      bool selected = !stored.empty();
      switch (mode) {
        case SelectMode::kReplace:
          if (selected) {
            keep.insert(stored.begin(), stored.end());
          } else {
            keep.insert(b.Reference());
            step.added_branches.push_back(b.Reference());
          }
          break;
        case SelectMode::kAdd:
          if (!selected) step.added_branches.push_back(b.Reference());
          break;
        case SelectMode::kRemove:
          step.removed_branches.insert(step.removed_branches.end(), stored.begin(), stored.end());
          break;
        case SelectMode::kToggle:
          if (selected) {
            step.removed_branches.insert(step.removed_branches.end(), stored.begin(), stored.end());
          } else {
            step.added_branches.push_back(b.Reference());
          }
          break;
      }
    }
    if (mode == SelectMode::kReplace)
      for (const Link& l : branches_)
        if (!keep.count(l)) step.removed_branches.push_back(l);
    for (const Link& l : step.removed_branches) branches_.erase(l);
    for (const Link& l : step.added_branches) branches_.insert(l);
  };

  switch (request.target) {
    case SelectTarget::kNodes: {
      SKL_RETURN_IF_ERROR(RequireKnownNodes(s, request.nodes));
      apply_nodes(std::unordered_set<NodeId>(request.nodes.begin(), request.nodes.end()));
      break;
    }
    case SelectTarget::kBranchNodes: {
      SKL_ASSIGN_OR_RETURN(std::vector<Branch> bs, RequireBranches(s, request.branches));
      std::unordered_set<NodeId> r;
      for (const Branch& b : bs) r.insert(b.nodes.begin(), b.nodes.end());
      apply_nodes(r);
      break;
    }
    case SelectTarget::kKind: {
      std::unordered_set<NodeId> r;
      s.ForEachNode([&](const Node& n) {
        if (KindMatches(s, n, request.kind)) r.insert(n.id);
      });
      apply_nodes(r);
      break;
    }
    case SelectTarget::kType:
    case SelectTarget::kTag: {
      std::unordered_set<NodeId> r;
      const bool by_type = request.target == SelectTarget::kType;
      s.ForEachNode([&](const Node& n) {
        if (by_type ? n.type == request.type : n.tags.contains(request.tag)) r.insert(n.id);
      });
      apply_nodes(r);
      break;
    }
    case SelectTarget::kAllNodes: {
      std::unordered_set<NodeId> r;
      r.reserve(s.NodeCount());
      s.ForEachNode([&](const Node& n) { r.insert(n.id); });
      apply_nodes(r);
      break;
    }
    case SelectTarget::kBranches: {
      SKL_ASSIGN_OR_RETURN(std::vector<Branch> bs, RequireBranches(s, request.branches));
      apply_branches(bs);
      break;
    }
    case SelectTarget::kAllBranches:
      apply_branches(Branches(s));
      break;
    case SelectTarget::kNone:
      step.removed_nodes.assign(nodes_.begin(), nodes_.end());
      step.removed_branches.assign(branches_.begin(), branches_.end());
      nodes_.clear();
      branches_.clear();
      break;
  }
  SortStep(&step);
  Record(step);
  return step;
}

void Selection::Record(SelectionStep step) {
  if (step.empty()) return;
  undo_.push_back(std::move(step));
  while (undo_.size() > max_steps_) undo_.pop_front();
  redo_.clear();
}

StatusOr<SelectionStep> Selection::Undo(const Skeleton& s) {
  if (undo_.empty())
    return Status::FailedPrecondition("no selection step to undo").WithReason("NOTHING_TO_UNDO");
  SelectionStep step = std::move(undo_.back());
  undo_.pop_back();
  SelectionStep change;
  for (NodeId id : step.added_nodes)
    if (nodes_.erase(id)) change.removed_nodes.push_back(id);
  for (NodeId id : step.removed_nodes)
    if (s.Contains(id) && nodes_.insert(id).second) change.added_nodes.push_back(id);
  for (const Link& l : step.added_branches)
    if (branches_.erase(l)) change.removed_branches.push_back(l);
  for (const Link& l : step.removed_branches)
    if (s.HasLink(l.a, l.b) && branches_.insert(l).second) change.added_branches.push_back(l);
  redo_.push_back(std::move(step));
  while (redo_.size() > max_steps_) redo_.pop_front();
  return change;
}

StatusOr<SelectionStep> Selection::Redo(const Skeleton& s) {
  if (redo_.empty())
    return Status::FailedPrecondition("no selection step to redo").WithReason("NOTHING_TO_REDO");
  SelectionStep step = std::move(redo_.back());
  redo_.pop_back();
  SelectionStep change;
  for (NodeId id : step.removed_nodes)
    if (nodes_.erase(id)) change.removed_nodes.push_back(id);
  for (NodeId id : step.added_nodes)
    if (s.Contains(id) && nodes_.insert(id).second) change.added_nodes.push_back(id);
  for (const Link& l : step.removed_branches)
    if (branches_.erase(l)) change.removed_branches.push_back(l);
  for (const Link& l : step.added_branches)
    if (s.HasLink(l.a, l.b) && branches_.insert(l).second) change.added_branches.push_back(l);
  undo_.push_back(std::move(step));
  while (undo_.size() > max_steps_) undo_.pop_front();
  return change;
}

void Selection::Prune(const Edit& applied) {
  if (!nodes_.empty())
    for (const Node& n : applied.removed_nodes) nodes_.erase(n.id);
  if (!branches_.empty())
    for (const Link& l : applied.removed_links) branches_.erase(l);
}

std::vector<NodeId> Selection::SortedNodes() const {
  std::vector<NodeId> out(nodes_.begin(), nodes_.end());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Link> Selection::SortedBranches() const {
  std::vector<Link> out(branches_.begin(), branches_.end());
  std::sort(out.begin(), out.end());
  return out;
}

SelectionData Selection::ToData() const {
  SelectionData d;
  d.nodes = SortedNodes();
  d.branches = SortedBranches();
  d.undo = undo_;
  d.redo = redo_;
  return d;
}

Selection Selection::FromData(const Skeleton& s, const SelectionData& data, std::size_t max_steps) {
  Selection sel(max_steps);
  for (NodeId id : data.nodes)
    if (s.Contains(id)) sel.nodes_.insert(id);
  for (const Link& l : data.branches)
    if (s.HasLink(l.a, l.b)) sel.branches_.insert(MakeLink(l.a, l.b));
  auto newest = [&](const std::deque<SelectionStep>& from, std::deque<SelectionStep>* to) {
    std::size_t skip = from.size() > sel.max_steps_ ? from.size() - sel.max_steps_ : 0;
    to->assign(from.begin() + static_cast<std::ptrdiff_t>(skip), from.end());
  };
  newest(data.undo, &sel.undo_);
  newest(data.redo, &sel.redo_);
  return sel;
}

}  // namespace skeletonlab
