#include "mesh_commands.h"

#include <algorithm>
#include <cstdio>

#include <openssl/evp.h>

#include "convert/convert.h"
#include "skeletonlab/cgal/extract.h"
#include "skeletonlab/cgal/surface_index.h"
#include "skeletonlab/mesh/mesh_io.h"
#include "skeletonlab/ops/align_to_mesh.h"
#include "skeletonlab/ops/check.h"
#include "skeletonlab/ops/estimate_radii.h"
#include "skeletonlab/ops/fix_external.h"
#include "skeletonlab/ops/recenter.h"

namespace skeletonlab::server {
namespace {

// SHA-256 of the bytes, hex: a content id nobody can forge another file for
// (mesh access is granted per id, see Store::IsMeshUser).
std::string ContentId(const std::string& data) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  SKL_CHECK(EVP_Digest(data.data(), data.size(), md, &len, EVP_sha256(), nullptr) == 1);
  static const char kDigits[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out.push_back(kDigits[md[i] >> 4]);
    out.push_back(kDigits[md[i] & 15]);
  }
  return out;
}

}  // namespace

StatusOr<std::shared_ptr<const SurfaceQuery>> BuildSurface(const TriangleMesh& mesh) {
  return BuildSurfaceQuery(mesh);
}

StatusOr<std::pair<TriangleMesh, v1::Mesh>> ParseUpload(const std::string& data,
                                                       const std::string& file_name,
                                                       std::size_t max_faces) {
  MeshFormat format = file_name.empty() ? MeshFormat::kAuto : MeshFormatFromPath(file_name);
  SKL_ASSIGN_OR_RETURN(MeshImport parsed, ParseMesh(data, format));
  if (parsed.mesh.FaceCount() > max_faces)
    return Status::ResourceExhausted("the mesh has " + std::to_string(parsed.mesh.FaceCount()) +
                                     " faces; the limit is " + std::to_string(max_faces))
        .WithReason("TOO_MANY_FACES");
  MeshInfo info = ComputeMeshInfo(parsed.mesh);
  v1::Mesh m;
  m.set_id(ContentId(data));
  std::string name = file_name;
  std::size_t slash = name.find_last_of('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  m.set_name(name);
  m.set_vertices(info.vertices);
  m.set_faces(info.faces);
  m.set_components(info.components);
  m.set_closed(info.closed);
  m.set_manifold(info.manifold);
  ToProto(info.bounds_min, m.mutable_bounds_min());
  ToProto(info.bounds_max, m.mutable_bounds_max());
  return std::make_pair(std::move(parsed.mesh), std::move(m));
}

StatusOr<BoundCommand> BindMeshCommand(const v1::Command& c, const std::string& op,
                                       const SurfaceQuery* surface) {
  BoundCommand b;
  b.op = op;
  // Without a mesh the command fails when it runs, with the reason.
  auto need = [op](const SurfaceQuery* s) -> Status {
    if (s == nullptr)
      return Status::FailedPrecondition(op + " needs the document's mesh: attach one first")
          .WithReason("NO_MESH");
    return Status::Ok();
  };
  switch (c.op_case()) {
    case v1::Command::kFixExternal: {
      ops::FixExternalParams p;
      if (c.fix_external().has_epsilon()) p.epsilon = c.fix_external().epsilon();
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(c.fix_external().has_protect_types(), c.fix_external().protect_types()));
      b.run = [p, surface, need](const Skeleton& s) -> StatusOr<OpResult> {
        SKL_RETURN_IF_ERROR(need(surface));
        return ops::FixExternal(s, p, *surface);
      };
      break;
    }
    case v1::Command::kRecenter: {
      const auto& m = c.recenter();
      ops::RecenterParams p;
      switch (m.method()) {
        case v1::RecenterOp::ELLIPSE_FIT: p.method = ops::RecenterMethod::kEllipseFit; break;
        case v1::RecenterOp::SQEM: p.method = ops::RecenterMethod::kSqem; break;
        case v1::RecenterOp::CUTTING_PLANE: p.method = ops::RecenterMethod::kCuttingPlane; break;
        default: p.method = ops::RecenterMethod::kIterative; break;
      }
      for (auto n : m.nodes()) p.nodes.push_back(NodeId{n});
      if (m.has_rays()) p.rays = static_cast<int>(m.rays());
      if (m.has_iterations()) p.iterations = static_cast<int>(m.iterations());
      if (m.has_convergence()) p.convergence = m.convergence();
      if (m.has_max_passes()) p.max_passes = static_cast<int>(std::min<std::uint32_t>(m.max_passes(), 1u << 30));
      if (m.has_z_score_limit()) p.z_score_limit = m.z_score_limit();
      if (m.has_update_radii()) p.update_radii = m.update_radii();
      p.protect_branching_zones = m.protect_branching_zones();
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(m.has_protect_types(), m.protect_types()));
      b.run = [p, surface, need](const Skeleton& s) -> StatusOr<OpResult> {
        SKL_RETURN_IF_ERROR(need(surface));
        return ops::Recenter(s, p, *surface);
      };
      break;
    }
    case v1::Command::kEstimateRadii: {
      ops::EstimateRadiiParams p;
      for (auto n : c.estimate_radii().nodes()) p.nodes.push_back(NodeId{n});
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(c.estimate_radii().has_protect_types(), c.estimate_radii().protect_types()));
      b.run = [p, surface, need](const Skeleton& s) -> StatusOr<OpResult> {
        SKL_RETURN_IF_ERROR(need(surface));
        return ops::EstimateRadii(s, p, *surface);
      };
      break;
    }
    case v1::Command::kAlignToMesh: {
      ops::AlignToMeshParams p;
      b.run = [p, surface, need](const Skeleton& s) -> StatusOr<OpResult> {
        SKL_RETURN_IF_ERROR(need(surface));
        return ops::AlignToMesh(s, p, *surface);
      };
      break;
    }
    default:
      return Status::Internal("not a mesh command: " + op);
  }
  return b;
}

StatusOr<v1::CheckReport> RunCheck(const Skeleton& s, const SurfaceQuery* surface) {
  ops::CheckParams params;
  SKL_ASSIGN_OR_RETURN(ops::CheckReport r, ops::Check(s, params, surface));
  v1::CheckReport out;
  out.set_nodes(r.nodes);
  out.set_links(r.links);
  v1::KindCounts* k = out.mutable_kinds();
  k->set_leaf(r.kinds.leaf);
  k->set_joint(r.kinds.joint);
  k->set_branching(r.kinds.branching);
  k->set_articulation(r.kinds.articulation);
  k->set_isolated(r.kinds.isolated);
  out.set_leaf_ending_branches(r.branches.leaf_ending);
  out.set_internal_branches(r.branches.internal);
  out.set_looping_branches(r.branches.looping);
  out.set_ring_branches(r.branches.ring);
  out.set_components(r.components);
  out.set_loops(r.loops);
  out.set_typed(r.typed);
  for (NodeId n : r.somas) out.add_somas(Value(n));
  for (NodeId n : r.components_without_soma) out.add_components_without_soma(Value(n));
  for (NodeId n : r.components_with_several_somas)
    out.add_components_with_several_somas(Value(n));
  out.set_has_mesh(r.has_mesh && r.mesh_closed);
  out.set_nodes_outside(r.outside_nodes.size());
  for (NodeId n : r.outside_nodes) out.add_outside_nodes(Value(n));
  out.set_spurious_candidates(r.spurious_branches.size());
  for (const Link& l : r.spurious_branches) ToProto(l, out.add_spurious_branches());
  out.set_intersecting_leaf_balls(r.intersecting_leaves.size());
  for (NodeId n : r.intersecting_leaves) out.add_intersecting_leaves(Value(n));
  out.set_zero_radii(r.zero_radius_nodes.size());
  out.set_non_finite_radii(r.non_finite_radius_nodes.size());
  out.set_duplicate_positions(r.duplicate_nodes.size());
  out.set_total_length(r.total_length);
  out.set_centeredness(r.centeredness);
  out.set_mesh_attached(r.has_mesh);
  out.set_mesh_closed(r.has_mesh && r.mesh_closed);
  out.set_surface_distance_mean(r.surface_distance_mean);
  out.set_surface_distance_max(r.surface_distance_max);
  if (r.surface_distance_max >= 0) out.set_farthest_from_surface(Value(r.farthest_from_surface));
  out.set_centeredness_nodes(r.centeredness_nodes);
  out.set_max_centeredness(r.max_centeredness);
  return out;
}

StatusOr<Skeleton> RunExtract(const LiveMesh& mesh, const v1::ExtractParams& p,
                              const std::function<void(const v1::Progress&)>& progress,
                              const std::function<bool()>& cancelled) {
  ExtractParams params;
  if (p.has_max_triangle_angle()) params.max_triangle_angle = p.max_triangle_angle();
  if (p.has_min_edge_length()) params.min_edge_length = p.min_edge_length();
  if (p.has_max_iterations()) params.max_iterations = static_cast<int>(p.max_iterations());
  if (p.has_area_variation_factor()) params.area_variation_factor = p.area_variation_factor();
  if (p.has_quality_speed_tradeoff()) params.quality_speed_tradeoff = p.quality_speed_tradeoff();
  if (p.has_medially_centered_speed_tradeoff())
    params.medially_centered_speed_tradeoff = p.medially_centered_speed_tradeoff();
  if (p.has_is_medially_centered()) params.is_medially_centered = p.is_medially_centered();
  std::atomic<bool> cancel{false};
  auto on_progress = [&](const ExtractProgress& e) {
    if (cancelled && cancelled()) cancel = true;
    v1::Progress pr;
    pr.set_stage("contracting");
    pr.set_fraction(e.overall);
    char area[32];
    std::snprintf(area, sizeof area, "%.3g%%", 100 * e.area_ratio);
    pr.set_message((e.components > 1 ? "component " + std::to_string(e.component + 1) + " of " +
                                           std::to_string(e.components) + ", "
                                     : std::string()) +
                   "step " + std::to_string(e.iteration) + ", area " + area + " of the mesh's");
    if (progress) progress(pr);
  };
  SKL_ASSIGN_OR_RETURN(ExtractResult r,
                       ExtractSkeleton(*mesh.mesh, params, on_progress, &cancel));
  if (cancel) return Status::Cancelled("cancelled; nothing was created");
  return std::move(r.skeleton);
}

}  // namespace skeletonlab::server
