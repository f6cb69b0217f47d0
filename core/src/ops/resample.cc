#include "skeletonlab/ops/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "ops/branch_util.h"
#include "skeletonlab/algo/catmull_rom.h"
#include "skeletonlab/algo/polyline.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

namespace {

Status TooMany(double wanted) {
  char about[32];
  std::snprintf(about, sizeof about, "%.3g", wanted);
  return Status::ResourceExhausted(std::string("resample would place about ") + about +
                                   " nodes, more than the limit of " +
                                   std::to_string(kMaxResampleNodes))
      .WithReason("TOO_MANY_NODES");
}

Status CheckParams(const ResampleParams& p) {
  switch (p.mode) {
    case ResampleMode::kCount:
      if (p.count < 1)
        return Status::InvalidArgument("node count must be positive, got " +
                                       std::to_string(p.count))
            .WithReason("BAD_COUNT");
      if (p.count > kMaxResampleNodes) return TooMany(double(p.count));
      return Status::Ok();
    case ResampleMode::kSpacing:
      if (!std::isfinite(p.spacing) || p.spacing <= 0)
        return Status::InvalidArgument("spacing must be finite and positive, got " +
                                       std::to_string(p.spacing))
            .WithReason("BAD_SPACING");
      return Status::Ok();
    case ResampleMode::kPercentage:
      if (!std::isfinite(p.percentage) || p.percentage <= 0)
        return Status::InvalidArgument("percentage must be finite and positive, got " +
                                       std::to_string(p.percentage))
            .WithReason("BAD_PERCENTAGE");
      return Status::Ok();
  }
  return Status::InvalidArgument("unknown resample mode").WithReason("BAD_MODE");
}

}  // namespace

StatusOr<OpResult> Resample(const Skeleton& s, const ResampleParams& p) {
  SKL_RETURN_IF_ERROR(CheckParams(p));
  SKL_ASSIGN_OR_RETURN(std::vector<Branch> branches, internal::SelectBranches(s, p.branches));
  EditBuilder b(s);
  const double limit = double(kMaxResampleNodes);
  double created = 0;  // interior nodes placed so far
  internal::BranchNodeTally tally;
  std::int64_t change = 0;  // nodes after minus nodes before
  std::vector<algo::Point> points, stretch_points;
  std::vector<double> radii, stretch_radii;
  std::vector<NodeId> kept_nodes;
  for (const Branch& br : branches) {
    internal::BranchPlan plan = internal::PlanBranch(b, br, &p.protect);
    kept_nodes.insert(kept_nodes.end(), plan.protected_interior.begin(),
                      plan.protected_interior.end());
    internal::Geometry(b, plan.nodes, &points, &radii);
    const std::size_t k = plan.stretches.size();
    std::vector<double> lengths(k);
    std::vector<std::size_t> required(k);
    for (std::size_t i = 0; i < k; ++i) {
      const auto& st = plan.stretches[i];
      lengths[i] = algo::PolylineLength(
          std::span<const algo::Point>(points).subspan(st.begin, st.end - st.begin + 1));
      required[i] = st.required_interior;
    }
    const std::size_t minimum = plan.MinimumCount();
    std::vector<std::size_t> interior;
    switch (p.mode) {
      case ResampleMode::kCount: {
        if (std::size_t(p.count) < minimum)
          return Status::InvalidArgument(
                     "branch " + ToString(br.Reference()) + " needs at least " +
                     std::to_string(minimum) + " nodes (its fixed nodes " + JoinIds(plan.fixed) +
                     (minimum > plan.fixed_count ? " and the nodes its topology needs" : "") +
                     "), got a count of " + std::to_string(p.count))
              .WithReason("BAD_COUNT")
              .WithNodes(plan.fixed);
        const double wanted = double(std::size_t(p.count) - plan.fixed_count);
        if (created + wanted > limit) return TooMany(created + wanted);
        interior =
            algo::DistributeSamples(lengths, required, std::size_t(p.count) - plan.fixed_count);
        break;
      }
      case ResampleMode::kPercentage: {
        double target = std::round(p.percentage / 100.0 * double(plan.node_count));
        if (created + target > limit) return TooMany(created + target);
        std::size_t count = std::max(minimum, static_cast<std::size_t>(target));
        interior = algo::DistributeSamples(lengths, required, count - plan.fixed_count);
        break;
      }
      case ResampleMode::kSpacing: {
        interior.resize(k);
        for (std::size_t i = 0; i < k; ++i) {
          double links = std::round(lengths[i] / p.spacing);
          if (created + links > limit) return TooMany(created + links);
          std::size_t m = links >= 1 ? static_cast<std::size_t>(links) - 1 : 0;
          interior[i] = std::max(required[i], m);
        }
        break;
      }
    }
    std::size_t placed = 0;
    for (std::size_t m : interior) placed += m;
    created += double(placed);
    if (created > limit) return TooMany(created);

    const bool closed = internal::IsClosed(br);
    const std::size_t last = plan.nodes.size() - 1;
    for (std::size_t i = 0; i < k; ++i) {
      const auto& st = plan.stretches[i];
      const std::size_t len = st.end - st.begin + 1;
      std::span<const algo::Point> pts =
          std::span<const algo::Point>(points).subspan(st.begin, len);
      std::span<const double> rad = std::span<const double>(radii).subspan(st.begin, len);
      std::vector<algo::PolylineSample> samples;
      if (p.curve == ResampleCurve::kCatmullRom) {
        std::optional<algo::Point> before, after;
        if (st.begin > 0)
          before = points[st.begin - 1];
        else if (closed && last >= 2)
          before = points[last - 1];
        if (st.end < last)
          after = points[st.end + 1];
        else if (closed && last >= 2)
          after = points[1];
        samples = algo::ResampleCatmullRom(pts, rad, interior[i] + 2, before, after);
      } else {
        samples = algo::ResampleByArcLength(pts, rad, interior[i] + 2);
      }
      SKL_RETURN_IF_ERROR(internal::ReplaceInterior(
          b, plan.StretchNodes(st),
          std::span<const algo::PolylineSample>(samples).subspan(1, interior[i])));
    }
    tally.Add(br);
    change += std::int64_t(plan.fixed_count + placed) - std::int64_t(plan.node_count);
  }
  const std::size_t nodes_before = tally.count();
  const std::size_t nodes_after = std::size_t(std::int64_t(nodes_before) + change);
  OpResult out;
  out.edit = b.Finish();
  out.report.kept = SortedUnique(std::move(kept_nodes));
  out.report.summary = "resampled " + std::to_string(branches.size()) +
                       (branches.size() == 1 ? " branch: " : " branches: ") +
                       std::to_string(nodes_before) + " -> " + std::to_string(nodes_after) +
                       " nodes";
  if (!p.branches.empty())
    for (const Branch& br : branches) out.report.branches.push_back(br.Reference());
  out.report.values = {{"branches", double(branches.size())},
                       {"nodes_before", double(nodes_before)},
                       {"nodes_after", double(nodes_after)}};
  return out;
}

}  // namespace skeletonlab::ops
