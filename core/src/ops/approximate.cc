#include "skeletonlab/ops/approximate.h"

#include <cmath>
#include <string>

#include "ops/branch_util.h"
#include "skeletonlab/algo/polyline.h"
#include "skeletonlab/algo/simplify.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

namespace {

// The default Douglas-Peucker tolerance of a branch (see the header).
double DefaultTolerance(const internal::BranchPlan& plan, std::span<const algo::Point> points,
                        std::span<const double> radii) {
  // Distinct nodes only: a closed branch repeats its first node at the end.
  const std::size_t n = plan.node_count;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += radii[i];
  double mean = n > 0 ? sum / double(n) : 0;
  if (mean > 0) return kDefaultToleranceRadiusFraction * mean;
  return kDefaultToleranceLengthFraction * algo::PolylineLength(points);
}

}  // namespace

StatusOr<OpResult> Approximate(const Skeleton& s, const ApproximateParams& p) {
  const bool dp = p.method == ApproximateMethod::kDouglasPeucker;
  if (dp && p.tolerance && (!std::isfinite(*p.tolerance) || *p.tolerance < 0))
    return Status::InvalidArgument("tolerance must be finite and >= 0, got " +
                                   std::to_string(*p.tolerance))
        .WithReason("BAD_TOLERANCE");
  if (!dp && (!std::isfinite(p.scale) || p.scale < 0))
    return Status::InvalidArgument("scale must be finite and >= 0, got " + std::to_string(p.scale))
        .WithReason("BAD_SCALE");
  SKL_ASSIGN_OR_RETURN(std::vector<Branch> branches, internal::SelectBranches(s, p.branches));
  EditBuilder b(s);
  internal::BranchNodeTally tally;
  std::size_t removed = 0;
  std::vector<algo::Point> points;
  std::vector<double> radii;
  std::vector<NodeId> kept_nodes;
  for (const Branch& br : branches) {
    internal::BranchPlan plan = internal::PlanBranch(b, br, &p.protect);
    kept_nodes.insert(kept_nodes.end(), plan.protected_interior.begin(),
                      plan.protected_interior.end());
    internal::Geometry(b, plan.nodes, &points, &radii);
    const double tolerance =
        dp ? (p.tolerance ? *p.tolerance : DefaultTolerance(plan, points, radii)) : 0.0;
    tally.Add(br);
    for (const auto& st : plan.stretches) {
      if (st.interior() == 0) continue;
      const std::size_t len = st.end - st.begin + 1;
      auto pts = std::span<const algo::Point>(points).subspan(st.begin, len);
      auto rad = std::span<const double>(radii).subspan(st.begin, len);
      std::vector<std::size_t> kept =
          dp ? algo::DouglasPeucker(pts, tolerance, st.required_interior)
             : algo::RadiusDistance(pts, rad, p.scale, st.required_interior);
      SKL_ASSIGN_OR_RETURN(std::size_t dropped,
                           internal::KeepSubset(b, plan.StretchNodes(st), kept));
      removed += dropped;
    }
  }
  OpResult out;
  out.edit = b.Finish();
  out.report.kept = SortedUnique(std::move(kept_nodes));
  const std::size_t nodes_before = tally.count();
  const std::size_t nodes_after = nodes_before - removed;
  out.report.summary = std::string("approximated ") + std::to_string(branches.size()) +
                       (branches.size() == 1 ? " branch" : " branches") + " with " +
                       (dp ? "Douglas-Peucker" : "radius distance") + ": " +
                       std::to_string(nodes_before) + " -> " + std::to_string(nodes_after) +
                       " nodes";
  if (!p.branches.empty())
    for (const Branch& br : branches) out.report.branches.push_back(br.Reference());
  out.report.values = {{"branches", double(branches.size())},
                       {"nodes_before", double(nodes_before)},
                       {"nodes_after", double(nodes_after)},
                       {"removed_nodes", double(removed)}};
  return out;
}

}  // namespace skeletonlab::ops
