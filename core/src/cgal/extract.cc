// Mean-curvature-flow skeletonization (CGAL) of each component of a closed
// mesh, stepped by hand so that progress is reported and cancellation honoured
// between contraction steps.
#include "skeletonlab/cgal/extract.h"

#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "skeletonlab/cgal/surface_index.h"

namespace skeletonlab {
namespace {

using K = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;
using CurveSkeleton = Skeletonization::Skeleton;

Status CheckParams(const ExtractParams& p) {
  auto bad = [](std::string what) {
    return Status::InvalidArgument(std::move(what)).WithReason("BAD_PARAMETER");
  };
  if (!(p.max_triangle_angle > 60 && p.max_triangle_angle < 180))
    return bad("max_triangle_angle must lie in (60, 180) degrees");
  if (!(p.min_edge_length > 0) || !std::isfinite(p.min_edge_length))
    return bad("min_edge_length must be a positive fraction of the bounding-box diagonal");
  if (p.max_iterations < 1) return bad("max_iterations must be at least 1");
  if (!(p.area_variation_factor >= 0) || !std::isfinite(p.area_variation_factor))
    return bad("area_variation_factor must be finite and >= 0");
  if (!(p.quality_speed_tradeoff > 0) || !std::isfinite(p.quality_speed_tradeoff))
    return bad("quality_speed_tradeoff must be finite and > 0");
  if (!(p.medially_centered_speed_tradeoff > 0) ||
      !std::isfinite(p.medially_centered_speed_tradeoff))
    return bad("medially_centered_speed_tradeoff must be finite and > 0");
  return Status::Ok();
}

bool Cancelled(const std::atomic<bool>* cancel) {
  return cancel != nullptr && cancel->load(std::memory_order_relaxed);
}

Status CancelledStatus() {
  return Status::Cancelled("extraction cancelled").WithReason("CANCELLED");
}

StatusOr<SurfaceMesh> ToSurfaceMesh(const TriangleMesh& part) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(part.vertices.size());
  for (const Vec3& p : part.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const Face& f : part.faces)
    if (sm.add_face(v[f[0]], v[f[1]], v[f[2]]) == SurfaceMesh::null_face())
      return Status::FailedPrecondition("the mesh is not manifold (a face cannot be added)")
          .WithReason("MESH_NOT_MANIFOLD");
  return sm;
}

// How far a component's contraction has come (ExtractProgress::fraction):
// the area variation falls from about 1 to area_variation_factor, roughly
// geometrically, so its logarithm measures the way done; the iteration cap
// bounds it from below. Below 1 until the last step.
double ContractionFraction(int iteration, const ExtractParams& params, double variation) {
  double by_count = params.max_iterations > 0
                        ? static_cast<double>(iteration) / params.max_iterations
                        : 0.0;
  double by_area = 0;
  if (params.area_variation_factor > 0 && params.area_variation_factor < 1 && variation > 0)
    by_area = std::log(std::min(1.0, variation)) / std::log(params.area_variation_factor);
  return std::clamp(std::max(by_count, by_area), 0.0, 0.99);
}

// One component: contraction steps until the area stops changing, then the
// curve. Appends its nodes and links to `out` (ids continue from out).
Status ExtractComponent(const TriangleMesh& part, const ExtractParams& params, std::size_t index,
                        std::size_t count, const ExtractProgressCallback& progress,
                        const std::atomic<bool>* cancel, Skeleton* out, int* iterations,
                        bool* converged) {
  SKL_ASSIGN_OR_RETURN(SurfaceMesh sm, ToSurfaceMesh(part));
  MeshInfo info = ComputeMeshInfo(part);
  Skeletonization mcf(sm);
  mcf.set_max_triangle_angle(params.max_triangle_angle * std::numbers::pi / 180.0);
  mcf.set_min_edge_length(params.min_edge_length * info.Diagonal());
  mcf.set_max_iterations(static_cast<std::size_t>(params.max_iterations));
  mcf.set_area_variation_factor(params.area_variation_factor);
  mcf.set_quality_speed_tradeoff(params.quality_speed_tradeoff);
  mcf.set_medially_centered_speed_tradeoff(params.medially_centered_speed_tradeoff);
  mcf.set_is_medially_centered(params.is_medially_centered);

  const double original_area = CGAL::Polygon_mesh_processing::area(sm);
  if (!(original_area > 0))
    return Status::InvalidArgument("a mesh component has no area").WithReason("EMPTY_MESH");
  // The loop of CGAL's contract_until_convergence, one step at a time.
  double last_area = 0;
  double fraction = 0;
  *iterations = 0;
  *converged = false;
  while (true) {
    if (Cancelled(cancel)) return CancelledStatus();
    mcf.contract_geometry();
    mcf.collapse_edges();
    mcf.split_faces();
    mcf.detect_degeneracies();
    ++*iterations;
    double area = CGAL::Polygon_mesh_processing::area(mcf.meso_skeleton());
    double variation = std::abs(last_area - area) / original_area;
    if (progress) {
      ExtractProgress p;
      p.component = index;
      p.components = count;
      p.iteration = *iterations;
      p.max_iterations = params.max_iterations;
      p.area_ratio = area / original_area;
      p.area_variation = variation;
      fraction = std::max(fraction, ContractionFraction(*iterations, params, variation));
      p.fraction = fraction;
      p.overall = (static_cast<double>(index) + fraction) / static_cast<double>(std::max<std::size_t>(1, count));
      progress(p);
    }
    if (variation < params.area_variation_factor) {
      *converged = true;
      break;
    }
    last_area = area;
    if (*iterations >= params.max_iterations) break;
  }
  if (Cancelled(cancel)) return CancelledStatus();

  CurveSkeleton curve;
  mcf.convert_to_skeleton(curve);
  std::vector<NodeId> ids;
  ids.reserve(boost::num_vertices(curve));
  for (auto v : CGAL::make_range(boost::vertices(curve))) {
    const K::Point_3& p = curve[v].point;
    Vec3 position(p.x(), p.y(), p.z());
    if (!position.allFinite())
      return Status::Internal("the skeletonization produced a non-finite position");
    ids.push_back(out->AddNewNode(position, 0.0));
  }
  for (auto e : CGAL::make_range(boost::edges(curve))) {
    NodeId a = ids[boost::source(e, curve)];
    NodeId b = ids[boost::target(e, curve)];
    if (a != b && !out->HasLink(a, b)) SKL_RETURN_IF_ERROR(out->AddLink(a, b));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<ExtractResult> ExtractSkeleton(const TriangleMesh& mesh, const ExtractParams& params,
                                        const ExtractProgressCallback& progress,
                                        const std::atomic<bool>* cancel) {
  SKL_RETURN_IF_ERROR(CheckParams(params));
  SKL_RETURN_IF_ERROR(CheckClosedManifold(mesh));
  TriangleMesh oriented = mesh;
  if (!OrientOutward(&oriented).orientable)
    return Status::FailedPrecondition("the mesh cannot be oriented consistently")
        .WithReason("MESH_NOT_ORIENTABLE");
  try {
    SKL_ASSIGN_OR_RETURN(std::shared_ptr<const SurfaceQuery> surface, BuildSurfaceQuery(oriented));
    std::vector<TriangleMesh> parts = SplitComponents(oriented);
    ExtractResult result;
    result.components = parts.size();
    for (std::size_t i = 0; i < parts.size(); ++i) {
      int iterations = 0;
      bool converged = false;
      SKL_RETURN_IF_ERROR(ExtractComponent(parts[i], params, i, parts.size(), progress, cancel,
                                           &result.skeleton, &iterations, &converged));
      result.iterations.push_back(iterations);
      result.converged.push_back(converged);
    }
    // Radii from the surface: the distance to the closest point.
    std::vector<Node> nodes;
    nodes.reserve(result.skeleton.NodeCount());
    result.skeleton.ForEachNode([&](const Node& n) { nodes.push_back(n); });
    for (Node& n : nodes) {
      n.radius = surface->Closest(n.position).distance;
      result.skeleton.SetNode(n);
    }
    return result;
  } catch (const std::exception& e) {
    return Status::Internal(std::string("skeletonization failed: ") + e.what());
  } catch (...) {
    return Status::Internal("skeletonization failed");
  }
}

}  // namespace skeletonlab
