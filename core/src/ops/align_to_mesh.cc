#include "skeletonlab/ops/align_to_mesh.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/text/counted.h"

namespace skeletonlab::ops {
namespace {

using Mat3 = Eigen::Matrix3d;

constexpr int kGrid = 64;  // rays per side of the grid that measures the mesh

struct Moments {
  double mass = 0;
  Vec3 first = Vec3::Zero();   // integral of x
  Mat3 second = Mat3::Zero();  // integral of x x^T

  Vec3 Centroid() const { return first / mass; }
  Mat3 Covariance() const {
    Vec3 c = Centroid();
    return second / mass - c * c.transpose();
  }
};

// Moments of the solid bounded by the surface, exact along each ray of a
// grid parallel to z; `samples` receives the surface points the rays met.
Moments SolidMoments(const SurfaceQuery& surface, std::vector<Vec3>* samples) {
  Moments m;
  const Vec3 lo = surface.BoundsMin(), hi = surface.BoundsMax();
  const Vec3 size = hi - lo;
  const double dx = size.x() / kGrid, dy = size.y() / kGrid, da = dx * dy;
  if (!(da > 0)) return m;
  const double start_z = lo.z() - 1e-3 * size.norm() - 1e-12;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const double x = lo.x() + (i + 0.5) * dx, y = lo.y() + (j + 0.5) * dy;
      std::vector<RayHit> hits = surface.CastRay(Vec3(x, y, start_z), Vec3::UnitZ());
      bool inside = false;
      double z0 = 0;
      for (const RayHit& h : hits) {
        samples->push_back(h.point);
        if (!inside && h.normal.z() < 0) {
          inside = true;
          z0 = h.point.z();
        } else if (inside && h.normal.z() > 0) {
          inside = false;
          const double z1 = h.point.z(), len = z1 - z0;
          const double sz = (z1 * z1 - z0 * z0) / 2, szz = (z1 * z1 * z1 - z0 * z0 * z0) / 3;
          m.mass += len * da;
          m.first += Vec3(x * len, y * len, sz) * da;
          Mat3 s;
          s << x * x * len, x * y * len, x * sz,  //
              x * y * len, y * y * len, y * sz,   //
              x * sz, y * sz, szz;
          m.second += s * da;
        }
      }
    }
  }
  return m;
}

// Moments of the skeleton's links as tubes (see the header).
Moments SkeletonMoments(const Skeleton& s) {
  Moments m;
  bool any_radius = false;
  s.ForEachNode([&](const Node& n) { any_radius |= n.radius > 0; });
  s.ForEachLink([&](Link l) {
    const Node& a = s.Get(l.a);
    const Node& b = s.Get(l.b);
    double length = (b.position - a.position).norm();
    double mean_r = 0.5 * (a.radius + b.radius);
    double w = any_radius ? length * mean_r * mean_r : length;
    if (!(w > 0)) return;
    const Vec3& p = a.position;
    const Vec3& q = b.position;
    m.mass += w;
    m.first += w * 0.5 * (p + q);
    m.second += w * ((p * p.transpose() + q * q.transpose()) / 3.0 +
                     (p * q.transpose() + q * p.transpose()) / 6.0);
  });
  if (m.mass > 0) return m;
  m = Moments{};
  s.ForEachNode([&](const Node& n) {
    m.mass += 1;
    m.first += n.position;
    m.second += n.position * n.position.transpose();
  });
  return m;
}

// Eigenvectors as columns, largest eigenvalue last, right-handed.
Mat3 Axes(const Mat3& covariance) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(covariance);
  Mat3 e = eig.eigenvectors();
  if (e.determinant() < 0) e.col(0) = -e.col(0);
  return e;
}

}  // namespace

StatusOr<OpResult> AlignToMesh(const Skeleton& s, const AlignToMeshParams& p,
                               const SurfaceQuery& surface) {
  if (s.empty())
    return Status::FailedPrecondition("the skeleton has no node to align")
        .WithReason("EMPTY_SKELETON");
  if (!surface.IsClosed())
    return Status::FailedPrecondition(
               "align-to-mesh needs a closed mesh, and the document's mesh is not closed")
        .WithReason("MESH_NOT_CLOSED");
  std::vector<Vec3> samples;
  Moments mesh = SolidMoments(surface, &samples);
  if (!(mesh.mass > 0))
    return Status::FailedPrecondition("the mesh encloses no measurable volume")
        .WithReason("EMPTY_MESH");
  Moments skel = SkeletonMoments(s);

  const Vec3 mesh_centre = mesh.Centroid(), skel_centre = skel.Centroid();
  const Mat3 em = Axes(mesh.Covariance()), es = Axes(skel.Covariance());

  // Scale from the extents along the major axes.
  bool any_radius = false;
  s.ForEachNode([&](const Node& n) { any_radius |= n.radius > 0; });
  double slo = INFINITY, shi = -INFINITY, mlo = INFINITY, mhi = -INFINITY;
  s.ForEachNode([&](const Node& n) {
    double t = (n.position - skel_centre).dot(es.col(2));
    double r = any_radius ? n.radius : 0.0;
    slo = std::min(slo, t - r);
    shi = std::max(shi, t + r);
  });
  for (const Vec3& q : samples) {
    double t = (q - mesh_centre).dot(em.col(2));
    mlo = std::min(mlo, t);
    mhi = std::max(mhi, t);
  }
  double scale = (shi - slo) > 0 && (mhi - mlo) > 0 ? (mhi - mlo) / (shi - slo) : 1.0;
  const bool has_axes = s.NodeCount() > 1 && (shi - slo) > 0;

  // The four rotations that map axes onto axes; keep the best fit.
  static const std::array<Eigen::Vector3d, 4> kSigns = {
      Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, -1, 1), Eigen::Vector3d(-1, 1, -1),
      Eigen::Vector3d(1, -1, -1)};
  std::vector<Node> nodes;
  nodes.reserve(s.NodeCount());
  s.ForEachNode([&](const Node& n) { nodes.push_back(n); });
  Mat3 best_rotation = Mat3::Identity();
  std::size_t best_inside = 0;
  double best_depth = -1;
  for (std::size_t c = 0; c < (has_axes ? kSigns.size() : 1); ++c) {
    Mat3 r = has_axes ? Mat3(em * kSigns[c].asDiagonal() * es.transpose()) : Mat3::Identity();
    std::size_t inside = 0;
    double depth = 0;
    for (const Node& n : nodes) {
      Vec3 q = mesh_centre + scale * r * (n.position - skel_centre);
      if (!surface.IsInside(q)) continue;
      ++inside;
      depth += surface.Closest(q).distance;
    }
    if (inside > best_inside || (inside == best_inside && depth > best_depth)) {
      best_inside = inside;
      best_depth = depth;
      best_rotation = r;
    }
  }

  EditBuilder b(s);
  for (Node n : nodes) {
    n.position = mesh_centre + scale * best_rotation * (n.position - skel_centre);
    n.radius *= scale;
    if (!n.position.allFinite() || !std::isfinite(n.radius))
      return Status::Internal("alignment produced a non-finite position").WithNodes({n.id});
    b.SetNode(n);
  }
  OpResult out;
  out.edit = b.Finish();
  double angle = std::acos(std::clamp((best_rotation.trace() - 1) / 2, -1.0, 1.0));
  out.report.summary = "aligned " + Counted(nodes.size(), "node", "nodes") + " to the mesh; " +
                       std::to_string(best_inside) + " inside it";
  out.report.values = {{"scale", scale},
                       {"rotation_angle", angle},
                       {"translation", (mesh_centre - skel_centre).norm()},
                       {"inside", static_cast<double>(best_inside)}};
  return out;
}

}  // namespace skeletonlab::ops
