#include "skeletonlab/mesh/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <string>

#include "skeletonlab/text/counted.h"

namespace skeletonlab {
namespace {

// Union-find with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), 0u);
  }
  std::uint32_t Find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void Union(std::uint32_t a, std::uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

// One directed edge of a face: face f, corner k, from faces[f][k] to
// faces[f][(k+1)%3]; lo/hi are its ends sorted.
struct EdgeRecord {
  std::uint32_t lo, hi;
  std::uint32_t face;
  std::uint8_t corner;
};

// Edge records sorted so that the faces of one undirected edge are adjacent.
std::vector<EdgeRecord> SortedEdges(const TriangleMesh& mesh) {
  std::vector<EdgeRecord> edges;
  edges.reserve(mesh.faces.size() * 3);
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    for (std::uint8_t k = 0; k < 3; ++k) {
      std::uint32_t a = face[k], b = face[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), f, k});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeRecord& x, const EdgeRecord& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.face < y.face;
  });
  return edges;
}

// Calls f(begin, end) for each group of records of one undirected edge.
template <typename F>
void ForEachEdgeGroup(const std::vector<EdgeRecord>& edges, F&& f) {
  std::size_t i = 0;
  while (i < edges.size()) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    f(i, j);
    i = j;
  }
}

bool Forward(const TriangleMesh& mesh, const EdgeRecord& e) {
  return mesh.faces[e.face][e.corner] == e.lo;
}

double TwiceArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).cross(c - a).norm();
}

bool IsDegenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  double longest = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  return TwiceArea(a, b, c) <= 1e-14 * longest || longest == 0.0;
}

// Vertex-connected component label per face; returns the number of components.
std::size_t FaceComponents(const TriangleMesh& mesh, std::vector<std::uint32_t>* label) {
  DisjointSets sets(mesh.vertices.size());
  for (const Face& f : mesh.faces) {
    sets.Union(f[0], f[1]);
    sets.Union(f[0], f[2]);
  }
  std::vector<std::uint32_t> root_label(mesh.vertices.size(), UINT32_MAX);
  std::size_t count = 0;
  label->assign(mesh.faces.size(), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    std::uint32_t r = sets.Find(mesh.faces[f][0]);
    if (root_label[r] == UINT32_MAX) root_label[r] = static_cast<std::uint32_t>(count++);
    (*label)[f] = root_label[r];
  }
  return count;
}

}  // namespace

Status ValidateMesh(const TriangleMesh& mesh) {
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite())
      return Status::InvalidArgument("mesh vertex " + std::to_string(v) +
                                     " has a non-finite coordinate")
          .WithReason("BAD_MESH");
  }
  const std::size_t n = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    for (std::uint32_t i : face)
      if (i >= n)
        return Status::InvalidArgument("mesh face " + std::to_string(f) + " uses vertex " +
                                       std::to_string(i) + " of " + std::to_string(n))
            .WithReason("BAD_MESH");
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2])
      return Status::InvalidArgument("mesh face " + std::to_string(f) + " repeats a vertex")
          .WithReason("BAD_MESH");
  }
  return Status::Ok();
}

MeshInfo ComputeMeshInfo(const TriangleMesh& mesh) {
  MeshInfo info;
  info.vertices = mesh.vertices.size();
  info.faces = mesh.faces.size();

  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Face& f : mesh.faces)
    for (std::uint32_t v : f) used[v] = true;
  bool first = true;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) {
      ++info.unreferenced_vertices;
      continue;
    }
    const Vec3& p = mesh.vertices[v];
    if (first) {
      info.bounds_min = info.bounds_max = p;
      first = false;
    } else {
      info.bounds_min = info.bounds_min.cwiseMin(p);
      info.bounds_max = info.bounds_max.cwiseMax(p);
    }
  }

  for (const Face& f : mesh.faces) {
    const Vec3& a = mesh.vertices[f[0]];
    const Vec3& b = mesh.vertices[f[1]];
    const Vec3& c = mesh.vertices[f[2]];
    if (IsDegenerate(a, b, c)) ++info.degenerate_faces;
    info.area += 0.5 * TwiceArea(a, b, c);
    info.volume += a.dot(b.cross(c)) / 6.0;
  }

  std::vector<std::uint32_t> label;
  info.components = FaceComponents(mesh, &label);

  // Edges: boundary, non-manifold, orientation; corners joined across
  // two-face edges give the fans around each vertex.
  std::vector<EdgeRecord> edges = SortedEdges(mesh);
  DisjointSets corners(mesh.faces.size() * 3);
  auto corner_at = [&](const EdgeRecord& e, std::uint32_t vertex) {
    std::uint32_t k = mesh.faces[e.face][e.corner] == vertex ? e.corner : (e.corner + 1) % 3;
    return e.face * 3 + k;
  };
  bool oriented = true;
  ForEachEdgeGroup(edges, [&](std::size_t i, std::size_t j) {
    std::size_t n = j - i;
    if (n == 1) {
      ++info.boundary_edges;
    } else if (n == 2) {
      const EdgeRecord& x = edges[i];
      const EdgeRecord& y = edges[i + 1];
      if (Forward(mesh, x) == Forward(mesh, y)) oriented = false;
      corners.Union(corner_at(x, x.lo), corner_at(y, x.lo));
      corners.Union(corner_at(x, x.hi), corner_at(y, x.hi));
    } else {
      ++info.non_manifold_edges;
    }
  });

  std::vector<std::uint32_t> fan(mesh.vertices.size(), UINT32_MAX);
  std::vector<bool> flagged(mesh.vertices.size(), false);
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      std::uint32_t v = mesh.faces[f][k];
      std::uint32_t root = corners.Find(f * 3 + k);
      if (fan[v] == UINT32_MAX) {
        fan[v] = root;
      } else if (fan[v] != root && !flagged[v]) {
        flagged[v] = true;
        ++info.non_manifold_vertices;
      }
    }
  }

  info.closed = !mesh.faces.empty() && info.boundary_edges == 0 && info.non_manifold_edges == 0;
  info.manifold = info.non_manifold_edges == 0 && info.non_manifold_vertices == 0;
  info.oriented = oriented;
  return info;
}

Status CheckClosedManifold(const TriangleMesh& mesh) {
  SKL_RETURN_IF_ERROR(ValidateMesh(mesh));
  MeshInfo info = ComputeMeshInfo(mesh);
  if (info.faces == info.degenerate_faces)
    return Status::InvalidArgument("the mesh has no face of non-zero area (" +
                                   std::to_string(info.faces) + " faces)")
        .WithReason("EMPTY_MESH");
  if (!info.manifold)
    return Status::FailedPrecondition(
               "the mesh is not manifold: " +
               Counted(info.non_manifold_edges, "edge", "edges") + " with more than two faces, " +
               Counted(info.non_manifold_vertices, "vertex", "vertices") +
               " where separate sheets meet")
        .WithReason("MESH_NOT_MANIFOLD");
  if (!info.closed)
    return Status::FailedPrecondition(
               "the mesh is not closed: " + std::to_string(info.boundary_edges) +
               " boundary edges (edges of a single face)")
        .WithReason("MESH_NOT_CLOSED");
  return Status::Ok();
}

OrientResult OrientOutward(TriangleMesh* mesh) {
  OrientResult result;
  const std::size_t nf = mesh->faces.size();
  if (nf == 0) return result;

  // Neighbour across each corner's edge (two-face edges only); whether the
  // neighbour traverses that edge in the same direction; whether the edge is
  // shared by exactly two faces.
  constexpr std::uint32_t kNone = UINT32_MAX;
  std::vector<std::uint32_t> neighbor(nf * 3, kNone);
  std::vector<bool> same_direction(nf * 3, false);
  std::vector<bool> open_edge(nf * 3, false);
  std::vector<EdgeRecord> edges = SortedEdges(*mesh);
  ForEachEdgeGroup(edges, [&](std::size_t i, std::size_t j) {
    if (j - i == 2) {
      const EdgeRecord& x = edges[i];
      const EdgeRecord& y = edges[i + 1];
      bool same = Forward(*mesh, x) == Forward(*mesh, y);
      neighbor[x.face * 3 + x.corner] = y.face;
      neighbor[y.face * 3 + y.corner] = x.face;
      same_direction[x.face * 3 + x.corner] = same;
      same_direction[y.face * 3 + y.corner] = same;
    } else {
      for (std::size_t r = i; r < j; ++r) open_edge[edges[r].face * 3 + edges[r].corner] = true;
      if (j - i > 2) result.orientable = false;
    }
  });

  // Propagate a flip flag over edge-connected components.
  std::vector<std::int8_t> flip(nf, -1);
  std::vector<std::uint32_t> component(nf, 0);
  std::vector<bool> component_closed;
  std::uint32_t components = 0;
  for (std::uint32_t seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    std::uint32_t c = components++;
    component_closed.push_back(true);
    flip[seed] = 0;
    component[seed] = c;
    std::queue<std::uint32_t> queue;
    queue.push(seed);
    while (!queue.empty()) {
      std::uint32_t f = queue.front();
      queue.pop();
      for (std::uint32_t k = 0; k < 3; ++k) {
        if (open_edge[f * 3 + k]) component_closed[c] = false;
        std::uint32_t g = neighbor[f * 3 + k];
        if (g == kNone) continue;
        std::int8_t want =
            same_direction[f * 3 + k] ? static_cast<std::int8_t>(1 - flip[f]) : flip[f];
        if (flip[g] < 0) {
          flip[g] = want;
          component[g] = c;
          queue.push(g);
        } else if (flip[g] != want) {
          result.orientable = false;
        }
      }
    }
  }

  // Signed volume per component after the flips; turn negative ones outward.
  std::vector<double> volume(components, 0.0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Face& face = mesh->faces[f];
    const Vec3& a = mesh->vertices[face[0]];
    const Vec3& b = mesh->vertices[face[1]];
    const Vec3& c = mesh->vertices[face[2]];
    double v = a.dot(b.cross(c)) / 6.0;
    volume[component[f]] += flip[f] ? -v : v;
  }
  for (std::uint32_t f = 0; f < nf; ++f) {
    std::uint32_t c = component[f];
    bool turn = component_closed[c] && volume[c] < 0;
    if (static_cast<bool>(flip[f]) != turn) {
      std::swap(mesh->faces[f][1], mesh->faces[f][2]);
      ++result.flipped_faces;
    }
  }
  return result;
}

std::vector<TriangleMesh> SplitComponents(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> label;
  std::size_t count = FaceComponents(mesh, &label);
  std::vector<TriangleMesh> parts(count);
  std::vector<std::uint32_t> new_index(mesh.vertices.size(), UINT32_MAX);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    TriangleMesh& part = parts[label[f]];
    Face out;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t v = mesh.faces[f][k];
      if (new_index[v] == UINT32_MAX) {
        new_index[v] = static_cast<std::uint32_t>(part.vertices.size());
        part.vertices.push_back(mesh.vertices[v]);
      }
      out[k] = new_index[v];
    }
    part.faces.push_back(out);
  }
  return parts;
}

std::size_t TriangulatePolygon(std::span<const Vec3> vertices,
                               std::span<const std::uint32_t> corners, std::vector<Face>* out) {
  std::vector<std::uint32_t> poly;
  poly.reserve(corners.size());
  for (std::uint32_t c : corners)
    if (poly.empty() || poly.back() != c) poly.push_back(c);
  while (poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
  if (poly.size() < 3) return 0;
  if (poly.size() == 3) {
    out->push_back({poly[0], poly[1], poly[2]});
    return 1;
  }

  // Newell normal and a 2D frame in which the polygon turns counter-clockwise.
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3& a = vertices[poly[i]];
    const Vec3& b = vertices[poly[(i + 1) % poly.size()]];
    normal += a.cross(b);
  }
  const std::size_t n = poly.size();
  auto fan = [&]() {
    for (std::size_t i = 1; i + 1 < n; ++i) out->push_back({poly[0], poly[i], poly[i + 1]});
    return n - 2;
  };
  if (!(normal.norm() > 0) || !normal.allFinite()) return fan();
  normal.normalize();
  Vec3 e1 = (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
  Vec3 e2 = normal.cross(e1);
  std::vector<Eigen::Vector2d> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& v = vertices[poly[i]];
    p[i] = Eigen::Vector2d(v.dot(e1), v.dot(e2));
  }
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  };
  auto inside = [&](const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const Eigen::Vector2d& c) {
    return cross(a, b, q) >= 0 && cross(b, c, q) >= 0 && cross(c, a, q) >= 0;
  };

  std::vector<std::size_t> ring(n);
  std::iota(ring.begin(), ring.end(), 0);
  std::size_t emitted = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t ear = m;     // a convex vertex with no other vertex inside
    std::size_t convex = m;  // fallback: any convex vertex
    for (std::size_t i = 0; i < m && ear == m; ++i) {
      const auto& a = p[ring[(i + m - 1) % m]];
      const auto& b = p[ring[i]];
      const auto& c = p[ring[(i + 1) % m]];
      if (cross(a, b, c) <= 0) continue;
      if (convex == m) convex = i;
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        if (j == i || j == (i + m - 1) % m || j == (i + 1) % m) continue;
        const auto& q = p[ring[j]];
        if (q == a || q == b || q == c) continue;
        if (inside(q, a, b, c)) empty = false;
      }
      if (empty) ear = i;
    }
    std::size_t i = ear != m ? ear : (convex != m ? convex : 0);
    out->push_back({poly[ring[(i + m - 1) % m]], poly[ring[i]], poly[ring[(i + 1) % m]]});
    ++emitted;
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
  }
  out->push_back({poly[ring[0]], poly[ring[1]], poly[ring[2]]});
  return emitted + 1;
}

}  // namespace skeletonlab
