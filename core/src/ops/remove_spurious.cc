#include "skeletonlab/ops/remove_spurious.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <string>
#include <unordered_set>

#include "ops/branch_util.h"
#include "skeletonlab/algo/spurious.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"
#include "skeletonlab/text/counted.h"

namespace skeletonlab::ops {

namespace {

// Leaf-ending with a branching end, or internal.
bool IsCandidateKind(const EditBuilder& b, const Branch& br) {
  if (br.kind == BranchKind::kInternal) return true;
  if (br.kind == BranchKind::kLeafEnding)
    return !(b.Degree(br.front()) == 1 && b.Degree(br.back()) == 1);
  return false;
}

algo::BranchEnds EndsOf(const EditBuilder& b, const Branch& br) {
  algo::BranchEnds e;
  const Node& x = b.Get(br.front());
  const Node& y = b.Get(br.back());
  e.a = x.position;
  e.radius_a = x.radius;
  e.b = y.position;
  e.radius_b = y.radius;
  for (std::size_t i = 0; i + 1 < br.nodes.size(); ++i)
    e.length += (b.Get(br.nodes[i + 1]).position - b.Get(br.nodes[i]).position).norm();
  return e;
}

struct Entry {
  double length;
  Link reference;
};
struct Longer {  // min-heap on (length, reference)
  bool operator()(const Entry& x, const Entry& y) const {
    if (x.length != y.length) return x.length > y.length;
    return y.reference < x.reference;
  }
};

}  // namespace

StatusOr<OpResult> RemoveSpurious(const Skeleton& s, const RemoveSpuriousParams& p) {
  if (!std::isfinite(p.scale) || p.scale < 0)
    return Status::InvalidArgument("scale must be finite and >= 0, got " + std::to_string(p.scale))
        .WithReason("BAD_SCALE");
  SKL_ASSIGN_OR_RETURN(std::vector<Branch> initial, internal::SelectBranches(s, p.branches));
  const bool restricted = !p.branches.empty();
  std::unordered_set<Link, LinkHash> eligible;
  if (restricted)
    for (const Branch& br : initial)
      for (std::size_t i = 0; i + 1 < br.nodes.size(); ++i)
        eligible.insert(MakeLink(br.nodes[i], br.nodes[i + 1]));
  auto is_eligible = [&](const Branch& br) {
    if (!restricted) return true;
    for (std::size_t i = 0; i + 1 < br.nodes.size(); ++i)
      if (eligible.count(MakeLink(br.nodes[i], br.nodes[i + 1]))) return true;
    return false;
  };

  EditBuilder b(s);
  std::priority_queue<Entry, std::vector<Entry>, Longer> queue;
  // The ends and length when `br` is a spurious candidate, else nothing.
  auto spurious = [&](const Branch& br) -> std::optional<algo::BranchEnds> {
    if (!IsCandidateKind(b, br) || !is_eligible(br)) return std::nullopt;
    algo::BranchEnds ends = EndsOf(b, br);
    if (!algo::EndBallsIntersect(ends, p.scale)) return std::nullopt;
    return ends;
  };
  auto consider = [&](const Branch& br) {
    if (auto ends = spurious(br)) queue.push({ends->length, br.Reference()});
  };
  for (const Branch& br : initial) consider(br);

  std::vector<Link> removed;
  std::vector<NodeId> survivors;
  std::vector<NodeId> kept_nodes;
  while (!queue.empty()) {
    Entry e = queue.top();
    queue.pop();
    if (!b.HasLink(e.reference.a, e.reference.b)) continue;  // removed since
    Branch br = internal::WalkBranch(b, e.reference.a, e.reference.b);
    if (br.Reference() != e.reference) continue;  // now part of a branch queued on its own
    std::optional<algo::BranchEnds> ends = spurious(br);
    if (!ends) continue;
    if (ends->length != e.length) {  // changed since it was queued: queue it again
      queue.push({ends->length, e.reference});
      continue;
    }
    Link name = br.Reference();
    for (std::size_t i = 0; i + 1 < br.nodes.size(); ++i)
      if (s.HasLink(br.nodes[i], br.nodes[i + 1])) {
        name = MakeLink(br.nodes[i], br.nodes[i + 1]);
        break;
      }
    internal::ProtectedRemoval plan =
        internal::PlanProtectedRemoval(b, br, InternalBranchPolicy::kMergeMidpoint, p.protect);
    if (!plan.blocked.empty()) {  // kept, with its protected nodes
      kept_nodes.insert(kept_nodes.end(), plan.blocked.begin(), plan.blocked.end());
      continue;
    }
    if (plan.policy != InternalBranchPolicy::kMergeMidpoint)
      kept_nodes.push_back(plan.policy == InternalBranchPolicy::kKeepStart ? br.front() : br.back());
    NodeId survivor{};
    SKL_RETURN_IF_ERROR(internal::RemoveBranchInto(b, br, plan.policy, &survivor));
    removed.push_back(name);
    survivors.push_back(survivor);
    // A merged node moved, so every branch at it changed; otherwise the branches
    // at the branching end changed only if it stopped being a branching node.
    if (br.kind == BranchKind::kInternal || b.Degree(survivor) <= 2) {
      std::vector<NodeId> around(b.Neighbors(survivor).begin(), b.Neighbors(survivor).end());
      for (NodeId nb : around)
        if (b.HasLink(survivor, nb)) consider(internal::WalkBranch(b, survivor, nb));
    }
  }

  OpResult out;
  out.edit = b.Finish();
  out.report.kept = SortedUnique(std::move(kept_nodes));
  std::sort(survivors.begin(), survivors.end());
  survivors.erase(std::unique(survivors.begin(), survivors.end()), survivors.end());
  for (NodeId id : survivors)
    if (b.Contains(id)) out.report.nodes.push_back(id);
  out.report.branches = removed;
  out.report.summary = "removed " + std::to_string(removed.size()) + " spurious branch" +
                       (removed.size() == 1 ? "" : "es") + " (" +
                       Counted(out.edit.removed_nodes.size(), "node", "nodes") + ")";
  out.report.values = {{"removed_branches", double(removed.size())},
                       {"removed_nodes", double(out.edit.removed_nodes.size())}};
  return out;
}

}  // namespace skeletonlab::ops
