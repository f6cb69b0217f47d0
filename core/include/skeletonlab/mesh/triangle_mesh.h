// TriangleMesh: a triangle mesh as plain arrays, and what can be said about it.
//
// The mesh library knows nothing of CGAL: a mesh is a vertex array and a face
// array of vertex indices. Readers (mesh_io.h) triangulate polygons on load, so
// every face here is a triangle; core/cgal builds its spatial index from these
// arrays.
//
//   ComputeMeshInfo   vertices, faces, components, closed, manifold, oriented,
//                     bounds, area and enclosed volume. O(F log F).
//   ValidateMesh      indices in range, coordinates finite, no repeated vertex in
//                     a face. O(V + F).
//   CheckClosedManifold  the refusal of operations that need a solid.
//   OrientOutward     makes the orientation consistent within every component and
//                     turns closed components outward (positive volume).
//   SplitComponents   one mesh per connected component.
//   TriangulatePolygon  ear clipping of a planar (or nearly planar) polygon.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

using Face = std::array<std::uint32_t, 3>;

struct TriangleMesh {
  std::vector<Vec3> vertices;  // model units
  // Vertex indices, counter-clockwise seen from outside when the mesh is
  // oriented outward (see OrientOutward).
  std::vector<Face> faces;

  std::size_t VertexCount() const { return vertices.size(); }
  std::size_t FaceCount() const { return faces.size(); }
  bool empty() const { return faces.empty(); }
};

struct MeshInfo {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  // Connected components of faces (faces that share a vertex are connected);
  // vertices no face uses are not counted.
  std::size_t components = 0;
  std::size_t unreferenced_vertices = 0;
  std::size_t degenerate_faces = 0;       // zero area (collinear or coincident corners)
  std::size_t boundary_edges = 0;         // edges of exactly one face
  std::size_t non_manifold_edges = 0;     // edges of three faces or more
  std::size_t non_manifold_vertices = 0;  // vertices whose faces form several fans
  // Every edge has exactly two faces (and the mesh has faces): a watertight
  // surface, so inside and outside have meaning.
  bool closed = false;
  // No non-manifold edge and no non-manifold vertex.
  bool manifold = false;
  // Every edge with two faces is traversed once in each direction.
  bool oriented = false;
  Vec3 bounds_min = Vec3::Zero();  // of the referenced vertices
  Vec3 bounds_max = Vec3::Zero();
  double area = 0;    // model units squared
  double volume = 0;  // signed enclosed volume; meaningful when closed and oriented

  double Diagonal() const { return (bounds_max - bounds_min).norm(); }
};

// INVALID_ARGUMENT when a face index is out of range, a face repeats a vertex,
// or a coordinate is not finite (the message names the first offender; reason
// BAD_MESH). An empty mesh is valid here (operations refuse it themselves).
Status ValidateMesh(const TriangleMesh& mesh);

// The figures above. REQUIRES: ValidateMesh(mesh) is OK.
MeshInfo ComputeMeshInfo(const TriangleMesh& mesh);

// What operations that need a solid ask of a mesh, in this order:
// INVALID_ARGUMENT when ValidateMesh fails (reason BAD_MESH) or there is no
// face of non-zero area (EMPTY_MESH); FAILED_PRECONDITION when it is
// non-manifold (MESH_NOT_MANIFOLD) or open (MESH_NOT_CLOSED), the message
// giving the counts of offending edges and vertices. O(F log F).
Status CheckClosedManifold(const TriangleMesh& mesh);

struct OrientResult {
  std::size_t flipped_faces = 0;
  // False when some component cannot be oriented consistently (a Moebius strip,
  // or an edge shared by more than two faces stops the propagation); such a
  // component is oriented as far as propagation reaches.
  bool orientable = true;
};

// Makes neighbouring faces agree (across edges with exactly two faces) within
// each component, then flips every closed component whose signed volume is
// negative, so normals point outward. REQUIRES: ValidateMesh(*mesh) is OK.
// O(F log F).
OrientResult OrientOutward(TriangleMesh* mesh);

// One mesh per connected component (as counted by ComputeMeshInfo), with its
// own compact vertex array, in order of their first face.
// REQUIRES: ValidateMesh(mesh) is OK.
std::vector<TriangleMesh> SplitComponents(const TriangleMesh& mesh);

// Triangulates a simple polygon given by `corners` (indices into `vertices`,
// in order) by ear clipping in the plane of its Newell normal, appending
// corners.size() - 2 triangles to `out` with the polygon's orientation.
// Consecutive repeated indices are dropped first. Returns the number of
// triangles appended (0 when fewer than 3 distinct corners remain). A polygon
// that is not simple, or is degenerate, still yields a valid fan-like
// triangulation of its corners. REQUIRES: every corner indexes `vertices`.
std::size_t TriangulatePolygon(std::span<const Vec3> vertices,
                               std::span<const std::uint32_t> corners, std::vector<Face>* out);

}  // namespace skeletonlab
