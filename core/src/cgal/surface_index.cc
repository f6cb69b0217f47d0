// SurfaceQuery on a CGAL AABB tree of the mesh's triangles. CGAL finds the
// candidate faces (closest point, faces along a ray, faces across a plane);
// the exact crossings are computed here in double precision from the mesh's
// own vertices, so that faces sharing an edge agree on every crossing point.
#include "skeletonlab/cgal/surface_index.h"
#include "skeletonlab/interrupt.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <string>
#include <unordered_map>
#include <vector>

namespace skeletonlab {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

K::Point_3 ToCgal(const Vec3& p) { return K::Point_3(p.x(), p.y(), p.z()); }
Vec3 FromCgal(const K::Point_3& p) { return Vec3(p.x(), p.y(), p.z()); }

// Directions for the inside test: unit vectors with no simple relation to
// the axes or to each other, so that a ray along one rarely meets an edge.
const std::array<Vec3, 9>& VoteDirections() {
  static const std::array<Vec3, 9> kDirections = [] {
    std::array<Vec3, 9> d = {
        Vec3(0.5773502691896258, 0.6123724356957945, 0.5400617248673217),
        Vec3(-0.7071067811865476, 0.3826834323650898, 0.5946035575013605),
        Vec3(0.1950903220161283, -0.8314696123025452, 0.5199797087443425),
        Vec3(-0.3090169943749474, -0.4539904997395468, -0.8358073613682702),
        Vec3(0.8910065241883679, -0.2079116908177593, -0.4035496469395468),
        Vec3(-0.2588190451025208, 0.9238795325112867, -0.2818049302224426),
        Vec3(0.6427876096865394, 0.1305261922200516, -0.7547095802227720),
        Vec3(-0.9063077870366499, -0.3420201433256687, 0.2486898871648548),
        Vec3(0.0871557427476582, 0.4694715627858908, 0.8788171126619653),
    };
    for (Vec3& v : d) v.normalize();
    return d;
  }();
  return kDirections;
}

class AabbSurfaceQuery final : public SurfaceQuery {
 public:
  explicit AabbSurfaceQuery(TriangleMesh mesh, const MeshInfo& info)
      : mesh_(std::move(mesh)), closed_(info.closed) {
    min_ = info.bounds_min;
    max_ = info.bounds_max;
    double diagonal = std::max((max_ - min_).norm(), 1e-300);
    length_tolerance_ = 1e-10 * diagonal;
    for (std::uint32_t f = 0; f < mesh_.faces.size(); ++f) {
      const Vec3& a = mesh_.vertices[mesh_.faces[f][0]];
      const Vec3& b = mesh_.vertices[mesh_.faces[f][1]];
      const Vec3& c = mesh_.vertices[mesh_.faces[f][2]];
      Vec3 n = (b - a).cross(c - a);
      double longest =
          std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
      if (!(n.norm() > 1e-14 * longest)) continue;  // zero area: no normal, left out
      face_of_.push_back(f);
      normals_.push_back(n.normalized());
      triangles_.emplace_back(ToCgal(a), ToCgal(b), ToCgal(c));
    }
    if (triangles_.empty()) return;  // refused by BuildSurfaceQuery
    tree_.insert(triangles_.cbegin(), triangles_.cend());
    tree_.build();
    tree_.accelerate_distance_queries();
    // Build every lazy structure now, so that concurrent queries only read.
    (void)tree_.closest_point_and_primitive(ToCgal(min_));
  }

  bool empty() const { return triangles_.empty(); }

  bool IsClosed() const override { return closed_; }
  Vec3 BoundsMin() const override { return min_; }
  Vec3 BoundsMax() const override { return max_; }

  SurfacePoint Closest(const Vec3& p) const override {
    PollInterrupt();
    auto [point, it] = tree_.closest_point_and_primitive(ToCgal(p));
    std::size_t i = static_cast<std::size_t>(it - triangles_.cbegin());
    SurfacePoint out;
    out.point = FromCgal(point);
    out.normal = normals_[i];
    out.face = face_of_[i];
    out.distance = (p - out.point).norm();
    return out;
  }

  bool IsInside(const Vec3& p) const override {
    PollInterrupt();
    if (!p.allFinite()) return false;
    if ((p.array() < min_.array()).any() || (p.array() > max_.array()).any()) return false;
    int inside = 0, outside = 0;
    for (const Vec3& d : VoteDirections()) {
      int crossings = 0;
      if (!CountCrossings(p, d, &crossings)) {
        if (crossings < 0) return false;  // p lies on the surface
        continue;                         // the ray met an edge or grazed a face
      }
      (crossings % 2 == 1 ? inside : outside) += 1;
      if (inside == 2 || outside == 2) break;
    }
    return inside > outside;
  }

  std::vector<RayHit> CastRay(const Vec3& origin, const Vec3& direction) const override {
    PollInterrupt();
    std::vector<RayHit> hits;
    if (!origin.allFinite() || !direction.allFinite() || direction.squaredNorm() == 0) return hits;
    std::vector<Primitive::Id> candidates;
    K::Ray_3 ray(ToCgal(origin), K::Vector_3(direction.x(), direction.y(), direction.z()));
    tree_.all_intersected_primitives(ray, std::back_inserter(candidates));
    for (Primitive::Id id : candidates) {
      std::size_t i = static_cast<std::size_t>(id - triangles_.cbegin());
      Crossing c = Cross(origin, direction, i);
      if (!c.hit || c.t <= length_tolerance_) continue;
      hits.push_back({c.t, origin + c.t * direction, normals_[i], face_of_[i]});
    }
    std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) { return a.t < b.t; });
    // A crossing through an edge or a vertex shows up once per face there.
    std::vector<RayHit> unique;
    for (const RayHit& h : hits) {
      if (!unique.empty() && h.t - unique.back().t <= 1e3 * length_tolerance_ &&
          (h.normal.dot(direction) > 0) == (unique.back().normal.dot(direction) > 0))
        continue;
      unique.push_back(h);
    }
    return unique;
  }

  std::vector<SectionCurve> Section(const Vec3& point, const Vec3& normal) const override {
    PollInterruptNow();  // a section costs milliseconds on a large mesh
    std::vector<SectionCurve> curves;
    if (!point.allFinite() || !normal.allFinite() || normal.squaredNorm() == 0) return curves;
    const Vec3 n = normal.normalized();
    std::vector<Primitive::Id> candidates;
    K::Plane_3 plane(ToCgal(point), K::Vector_3(n.x(), n.y(), n.z()));
    tree_.all_intersected_primitives(plane, std::back_inserter(candidates));
    if (candidates.empty()) return curves;

    // Every vertex is on the positive side (distance >= 0) or the negative
    // side; a crossing lies on an edge whose ends differ, at a point computed
    // from that edge alone, so both faces of the edge produce the same point.
    std::unordered_map<std::uint64_t, std::uint32_t> point_of_edge;
    std::vector<Vec3> points;
    std::vector<std::array<std::uint32_t, 2>> segments;
    std::vector<std::uint32_t> segment_face;  // index into normals_
    auto crossing = [&](std::uint32_t a, std::uint32_t b, double da, double db) {
      if (a > b) {
        std::swap(a, b);
        std::swap(da, db);
      }
      std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | b;
      auto [it, inserted] =
          point_of_edge.try_emplace(key, static_cast<std::uint32_t>(points.size()));
      if (inserted) {
        double t = da / (da - db);
        const Vec3& pa = mesh_.vertices[a];
        const Vec3& pb = mesh_.vertices[b];
        points.push_back(pa + t * (pb - pa));
      }
      return it->second;
    };
    for (Primitive::Id id : candidates) {
      const std::size_t tri = static_cast<std::size_t>(id - triangles_.cbegin());
      const Face& f = mesh_.faces[face_of_[tri]];
      double d[3];
      bool positive[3];
      for (int k = 0; k < 3; ++k) {
        d[k] = n.dot(mesh_.vertices[f[k]] - point);
        positive[k] = d[k] >= 0;
      }
      if (positive[0] == positive[1] && positive[1] == positive[2]) continue;
      std::uint32_t ends[2];
      int m = 0;
      for (int k = 0; k < 3; ++k) {
        int l = (k + 1) % 3;
        if (positive[k] != positive[l]) ends[m++] = crossing(f[k], f[l], d[k], d[l]);
      }
      segments.push_back({ends[0], ends[1]});
      segment_face.push_back(static_cast<std::uint32_t>(tri));
    }

    // Chain segments into polylines: open chains from points with one
    // segment first, then the closed loops.
    std::vector<std::vector<std::uint32_t>> at(points.size());
    for (std::uint32_t s = 0; s < segments.size(); ++s) {
      at[segments[s][0]].push_back(s);
      at[segments[s][1]].push_back(s);
    }
    std::vector<bool> used(segments.size(), false);
    auto walk = [&](std::uint32_t start, std::uint32_t first_segment) {
      SectionCurve curve;
      std::vector<Vec3>& out = curve.points;
      out.push_back(points[start]);
      std::uint32_t current = start;
      std::uint32_t s = first_segment;
      Vec3 closing_normal = Vec3::Zero();
      while (true) {
        used[s] = true;
        std::uint32_t next = segments[s][0] == current ? segments[s][1] : segments[s][0];
        if (next == start) {
          curve.closed = true;
          closing_normal = normals_[segment_face[s]];
          break;
        }
        if ((points[next] - out.back()).norm() > length_tolerance_) {
          out.push_back(points[next]);
          curve.normals.push_back(normals_[segment_face[s]]);
        }
        current = next;
        std::uint32_t following = UINT32_MAX;
        for (std::uint32_t c : at[current])
          if (!used[c]) {
            following = c;
            break;
          }
        if (following == UINT32_MAX) break;
        s = following;
      }
      if (curve.closed) {
        // The last segment found its way back to the start: it is the closing
        // one (its end, equal to the start, is dropped), or a closing segment
        // is still to be added.
        if (out.size() > 1 && (out.back() - out.front()).norm() <= length_tolerance_) {
          out.pop_back();
        } else {
          curve.normals.push_back(closing_normal);
        }
      }
      if (out.size() >= 2) curves.push_back(std::move(curve));
    };
    for (std::uint32_t p = 0; p < points.size(); ++p)
      if (at[p].size() == 1 && !used[at[p][0]]) walk(p, at[p][0]);
    for (std::uint32_t s = 0; s < segments.size(); ++s)
      if (!used[s]) walk(segments[s][0], s);
    return curves;
  }

 private:
  struct Crossing {
    bool hit = false;
    bool ambiguous = false;  // through an edge or a vertex, or along the face
    double t = 0;
  };

  // The crossing of the line origin + t * d with triangle i (Moeller-Trumbore).
  Crossing Cross(const Vec3& origin, const Vec3& d, std::size_t i) const {
    const Face& f = mesh_.faces[face_of_[i]];
    const Vec3& a = mesh_.vertices[f[0]];
    const Vec3 e1 = mesh_.vertices[f[1]] - a;
    const Vec3 e2 = mesh_.vertices[f[2]] - a;
    Crossing c;
    Vec3 pvec = d.cross(e2);
    double det = e1.dot(pvec);
    if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm()) {
      c.ambiguous = true;  // parallel to the face
      return c;
    }
    double inv = 1.0 / det;
    Vec3 tvec = origin - a;
    double u = tvec.dot(pvec) * inv;
    Vec3 qvec = tvec.cross(e1);
    double v = d.dot(qvec) * inv;
    double w = 1 - u - v;
    constexpr double kEdge = 1e-9;
    if (u < -kEdge || v < -kEdge || w < -kEdge) return c;
    c.hit = true;
    c.ambiguous = u < kEdge || v < kEdge || w < kEdge;
    c.t = e2.dot(qvec) * inv;
    return c;
  }

  // Crossings of the ray from p along d. False when the ray is ambiguous
  // (meets an edge or a vertex, or runs along a face); then *count is -1 if p
  // itself lies on the surface.
  bool CountCrossings(const Vec3& p, const Vec3& d, int* count) const {
    std::vector<Primitive::Id> candidates;
    K::Ray_3 ray(ToCgal(p), K::Vector_3(d.x(), d.y(), d.z()));
    tree_.all_intersected_primitives(ray, std::back_inserter(candidates));
    *count = 0;
    bool clear = true;
    for (Primitive::Id id : candidates) {
      Crossing c = Cross(p, d, static_cast<std::size_t>(id - triangles_.cbegin()));
      if (c.hit && std::abs(c.t) <= length_tolerance_) {
        *count = -1;
        return false;
      }
      if (c.hit && c.t < 0) continue;
      if (c.ambiguous) clear = false;
      if (c.hit) ++*count;
    }
    return clear;
  }

  TriangleMesh mesh_;
  bool closed_;
  Vec3 min_, max_;
  double length_tolerance_;
  std::vector<std::uint32_t> face_of_;  // mesh face of each indexed triangle
  std::vector<Vec3> normals_;           // outward unit normal of each indexed triangle
  Triangles triangles_;
  Tree tree_;
};

}  // namespace

StatusOr<std::shared_ptr<const SurfaceQuery>> BuildSurfaceQuery(const TriangleMesh& mesh) {
  SKL_RETURN_IF_ERROR(ValidateMesh(mesh));
  try {
    TriangleMesh oriented = mesh;
    MeshInfo info = ComputeMeshInfo(oriented);
    if (info.closed) OrientOutward(&oriented);
    auto query = std::make_shared<AabbSurfaceQuery>(std::move(oriented), info);
    if (query->empty())
      return Status::InvalidArgument("the mesh has no face of non-zero area (" +
                                     std::to_string(mesh.FaceCount()) + " faces)")
          .WithReason("EMPTY_MESH");
    return std::shared_ptr<const SurfaceQuery>(std::move(query));
  } catch (const std::exception& e) {
    return Status::Internal(std::string("building the mesh index failed: ") + e.what());
  } catch (...) {
    return Status::Internal("building the mesh index failed");
  }
}

}  // namespace skeletonlab
