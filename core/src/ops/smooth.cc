#include "skeletonlab/ops/smooth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "ops/branch_util.h"
#include "skeletonlab/algo/laplacian.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Smooth(const Skeleton& s, const SmoothParams& p) {
  if (p.iterations < 1 || p.iterations > kMaxSmoothIterations)
    return Status::InvalidArgument("iterations must be in 1.." +
                                   std::to_string(kMaxSmoothIterations) + ", got " +
                                   std::to_string(p.iterations))
        .WithReason("BAD_ITERATIONS");
  if (!std::isfinite(p.strength) || p.strength <= 0 || p.strength > 1)
    return Status::InvalidArgument("strength must be in (0, 1], got " + std::to_string(p.strength))
        .WithReason("BAD_STRENGTH");
  SKL_ASSIGN_OR_RETURN(std::vector<Branch> branches, internal::SelectBranches(s, p.branches));
  EditBuilder b(s);
  algo::LaplacianOptions options;
  options.iterations = p.iterations;
  options.strength = p.strength;
  std::size_t moved = 0;
  double max_shift = 0;
  std::vector<algo::Point> points;
  std::vector<double> radii;
  std::vector<std::uint8_t> fixed;
  std::vector<NodeId> kept_nodes;
  for (const Branch& br : branches) {
    const bool ring = br.kind == BranchKind::kRing;
    // A ring is a closed polyline without its repeated first node; every other
    // branch is open, and its two ends stay put.
    std::span<const NodeId> nodes(br.nodes.data(), ring ? br.nodes.size() - 1 : br.nodes.size());
    if (nodes.size() < 3) continue;
    internal::Geometry(b, nodes, &points, &radii);
    fixed.assign(nodes.size(), 0);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Node& n = s.Get(nodes[i]);
      const bool is_protected = IsProtected(n, p.protect);
      fixed[i] = n.articulation || is_protected;
      const bool end = !ring && (i == 0 || i + 1 == nodes.size());
      if (is_protected && !n.articulation && !end) kept_nodes.push_back(n.id);
    }
    options.closed = ring;
    std::vector<algo::Point> before = points;
    algo::LaplacianSmooth(points, p.radii ? std::span<double>(radii) : std::span<double>(), fixed,
                          options);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      Node n = s.Get(nodes[i]);
      if (n.position == points[i] && n.radius == radii[i]) continue;
      max_shift = std::max(max_shift, (points[i] - before[i]).norm());
      n.position = points[i];
      n.radius = radii[i];
      b.SetNode(n);
      ++moved;
    }
  }
  OpResult out;
  out.edit = b.Finish();
  out.report.kept = SortedUnique(std::move(kept_nodes));
  out.report.summary = "smoothed " + std::to_string(branches.size()) +
                       (branches.size() == 1 ? " branch" : " branches") + ", " +
                       std::to_string(moved) + (moved == 1 ? " node" : " nodes") + " moved";
  if (!p.branches.empty())
    for (const Branch& br : branches) out.report.branches.push_back(br.Reference());
  out.report.values = {{"branches", double(branches.size())},
                       {"moved_nodes", double(moved)},
                       {"max_shift", max_shift}};
  return out;
}

}  // namespace skeletonlab::ops
