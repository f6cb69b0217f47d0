#include "skeletonlab/ops/cleanup_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "ops/branch_util.h"
#include "skeletonlab/algo/simplify.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> CleanupClusters(const Skeleton& s, const CleanupClustersParams& p) {
  if (!std::isfinite(p.scale) || p.scale < 0)
    return Status::InvalidArgument("scale must be finite and >= 0, got " + std::to_string(p.scale))
        .WithReason("BAD_SCALE");
  EditBuilder b(s);
  std::size_t removed = 0;
  std::vector<NodeId> thinned_at;
  std::vector<algo::Point> points;
  std::vector<double> radii;
  std::vector<std::uint8_t> crowded;
  std::vector<NodeId> kept_nodes;
  for (const Branch& br : Branches(s)) {
    if (br.kind == BranchKind::kRing || br.nodes.size() < 3) continue;
    const std::size_t n = br.nodes.size();
    crowded.assign(n, 0);
    bool any = false;
    // Marks the crowded run of joints met walking from the end at `from` by
    // `step` (+1 or -1).
    auto walk = [&](std::ptrdiff_t from, std::ptrdiff_t step) {
      const Node& centre = s.Get(br.nodes[std::size_t(from)]);
      if (s.Degree(centre.id) < 3) return;
      bool marked = false;
      for (std::ptrdiff_t i = from + step; i > 0 && i < std::ptrdiff_t(n) - 1; i += step) {
        const Node& j = s.Get(br.nodes[std::size_t(i)]);
        if (j.articulation) break;
        // Protected and tagged nodes stay (PlanBranch fixes them too).
        if (IsProtected(j, p.protect) || !j.tags.empty()) {
          if ((j.position - centre.position).norm() < p.scale * (centre.radius + j.radius))
            kept_nodes.push_back(j.id);
          break;
        }
        if (!((j.position - centre.position).norm() < p.scale * (centre.radius + j.radius))) break;
        crowded[std::size_t(i)] = 1;
        marked = true;
      }
      if (marked) {
        thinned_at.push_back(centre.id);
        any = true;
      }
    };
    walk(0, 1);
    walk(std::ptrdiff_t(n) - 1, -1);
    if (!any) continue;
    internal::BranchPlan plan = internal::PlanBranch(b, br, &p.protect);
    internal::Geometry(b, plan.nodes, &points, &radii);
    for (const auto& st : plan.stretches) {
      std::vector<std::size_t> kept;
      for (std::size_t i = st.begin; i <= st.end; ++i)
        if (!crowded[i]) kept.push_back(i - st.begin);
      if (kept.size() == st.end - st.begin + 1) continue;
      algo::EnsureMinInterior(
          std::span<const algo::Point>(points).subspan(st.begin, st.end - st.begin + 1),
          st.required_interior, &kept);
      SKL_ASSIGN_OR_RETURN(std::size_t dropped,
                           internal::KeepSubset(b, plan.StretchNodes(st), kept));
      removed += dropped;
    }
  }
  OpResult out;
  out.edit = b.Finish();
  out.report.kept = SortedUnique(std::move(kept_nodes));
  std::sort(thinned_at.begin(), thinned_at.end());
  thinned_at.erase(std::unique(thinned_at.begin(), thinned_at.end()), thinned_at.end());
  out.report.nodes = thinned_at;
  out.report.summary = "removed " + std::to_string(removed) + (removed == 1 ? " node" : " nodes") +
                       " crowded around " + std::to_string(thinned_at.size()) +
                       (thinned_at.size() == 1 ? " branching node" : " branching nodes");
  out.report.values = {{"removed_nodes", double(removed)},
                       {"branching_nodes", double(thinned_at.size())}};
  return out;
}

}  // namespace skeletonlab::ops
