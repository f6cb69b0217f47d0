// check (docs/architecture.md, "Check and extract"): the quality report of a
// skeleton, read-only, with or without the document's mesh.
//
// Without a mesh: counts of nodes per kind and of branches per kind,
// components, loops, total length; spurious candidates (the branches
// remove-spurious would take: internal branches and leaf-ending branches with
// a branching end whose end balls intersect, distance between the ends <
// spurious_scale x the sum of their radii; looping branches, rings and chains
// between two leaves are not candidates); leaves whose ball
// intersects the ball of a node that is not on the leaf's own branch (its
// branching end counts as another node; the paper's quad-layout requirement,
// 3.1); zero and non-finite radii; duplicate positions (nodes closer than
// duplicate_tolerance x the skeleton's bounding-box diagonal to a node of
// smaller id).
// With a mesh, closed or open: the distance from every node's centre to the
// nearest point of the surface (mean, largest, and the node where it is
// largest); the nodes outside it (closed meshes only: inside and outside are
// not defined for an open or non-manifold mesh); and the centeredness figure: for every joint and leaf, the distance from the node to the area
// centroid of the nearest closed component of the section by its plane P_i
// (recenter's planes), divided by that section's equivalent radius
// sqrt(area / pi); reported as the mean and the maximum over the nodes where
// that closed section surrounds the node (0 is perfectly centred). A node
// outside its nearest closed curve (outside the shape, or beside a sliver of
// a non-manifold mesh) is not measured.
//
// Parameters:
//   spurious_scale        >= 0, default 1.0.
//   duplicate_tolerance   >= 0, fraction of the bounding-box diagonal, default
//                         1e-9 (0: only identical positions).
//   centeredness          default on: compute it (one plane section per node)
//                         when a mesh is given.
// Returns INVALID_ARGUMENT (BAD_PARAMETER) for a negative or non-finite
// parameter. Cost O(n log n) without a mesh (ball intersections through a
// uniform grid); with a mesh, one inside test and one section per node.
#pragma once

#include <cstddef>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct CheckParams {
  double spurious_scale = 1.0;
  double duplicate_tolerance = 1e-9;  // fraction of the bounding-box diagonal
  bool centeredness = true;
};

struct CheckReport {
  std::size_t nodes = 0;
  std::size_t links = 0;
  KindCounts kinds;
  BranchCounts branches;
  std::size_t components = 0;
  std::size_t loops = 0;
  double total_length = 0;  // model units

  std::vector<Link> spurious_branches;      // branch references, increasing
  std::vector<NodeId> intersecting_leaves;  // increasing ids
  std::vector<NodeId> zero_radius_nodes;
  std::vector<NodeId> non_finite_radius_nodes;
  // Nodes that duplicate the position of a node with a smaller id.
  std::vector<NodeId> duplicate_nodes;

  // Somas (docs/architecture.md, "Types, tags and locks"): connected groups
  // of type-1 nodes, each named by its node of largest radius, increasing.
  // For a typed skeleton (some node has a type), the components that have no
  // soma or several, each named by its smallest id: findings.
  bool typed = false;
  std::vector<NodeId> somas;
  std::vector<NodeId> components_without_soma;
  std::vector<NodeId> components_with_several_somas;

  bool has_mesh = false;
  bool mesh_closed = false;           // outside_nodes is meaningful only then
  std::vector<NodeId> outside_nodes;  // increasing ids
  // Distance from node centres to the surface, model units; -1 when not
  // measured (no mesh or no node). farthest_from_surface is the node of the
  // largest distance (the smallest id among equals).
  double surface_distance_mean = -1;
  double surface_distance_max = -1;
  NodeId farthest_from_surface{0};
  // Mean and maximum relative off-centre distance; -1 when not measured.
  double centeredness = -1;
  double max_centeredness = -1;
  std::size_t centeredness_nodes = 0;  // nodes measured
};

StatusOr<CheckReport> Check(const Skeleton& s, const CheckParams& p,
                            const SurfaceQuery* surface_or_null);

}  // namespace skeletonlab::ops
