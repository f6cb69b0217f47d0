// recenter (docs/architecture.md, "Skeleton-wide"; paper 4.4.2-4.4.3): moves
// nodes to the centre of the shape's local cross-section and, optionally, sets
// their radius from it.
//
// Every node N_i has planes P_i through it whose normal is the local skeletal
// direction: a leaf's from its neighbour to it, a joint's the sum of the unit
// directions to and from its neighbours, a branching node's one per incident
// link (the direction of that branch). On each plane a method finds a centre:
//   ITERATIVE      `rays` directions in the plane, paired opposite; along each,
//                  the nearest hit where the ray leaves the solid; for each
//                  pair with both hits, their midpoint. Centre = centroid of
//                  the midpoints, radius = mean half-distance of the pairs.
//                  Every pass recomputes the planes from the positions the
//                  previous pass left. On a circular section the midpoints
//                  of a node at offset d average to d / 2, so one pass
//                  removes only half of an offset: by default passes repeat
//                  until the mean shift of a pass is below `convergence` x
//                  the nodes' radii (at most `max_passes`); `iterations`
//                  N >= 1 makes exactly N passes instead.
//   ELLIPSE_FIT    the plane's section of the mesh, its connected component
//                  nearest to the node, the vertices and segment midpoints of
//                  that component (the set R), a direct least-squares ellipse
//                  (Fitzgibbon); centre = the ellipse's centre, radius = the
//                  distance from it to the surface.
//   SQEM           R as for ELLIPSE_FIT, filtered by the z-score of the
//                  points' distances to the node (points beyond
//                  `z_score_limit` dropped); the sphere best fitting the
//                  tangent planes of the surface at the remaining points
//                  (Thierry et al.'s spherical quadric error metric; the
//                  planes of the faces the section crosses, or of the closest
//                  surface points when the section carries no normals), its
//                  centre kept in the node's plane; radius = the sphere's.
//   CUTTING_PLANE  centroid of the midpoints of the nearest section
//                  component's segments, each weighted by its segment's length
//                  (so the mesh's tessellation does not bias it); radius =
//                  distance to the surface.
// A branching node's centre is the centroid of the centres found on the planes
// of its incident branches (its radius their mean, or the distance to the
// surface for the section methods); SQEM fits one sphere to the tangent
// planes gathered from all of them, its centre free in space.
//
// A method finds no answer on a plane when the rays miss, the section is
// empty, the fit is degenerate, or (on a closed mesh) the centre it finds is
// outside the solid. A node with no answer keeps its position and radius (for
// ITERATIVE, from the pass where it first found none, and is not iterated
// further) and is listed in the report.
//
// protect_branching_zones (the paper's two-step variant, end of 4.4.3): the
// nodes inside a branching node's ball (the branching node itself and, along
// each incident branch, the nodes from it up to the first one outside the
// ball) keep their position in the first step; in the second, the protected
// nodes strictly inside a branch are placed by linear interpolation, by arc
// length along the branch, between the nearest unprotected (recentred)
// nodes or branch ends on either side; their radii likewise when
// update_radii is on.
//
// Parameters:
//   method            ITERATIVE (default), ELLIPSE_FIT, SQEM, CUTTING_PLANE.
//   nodes             the nodes to recentre; empty: all nodes. Others stay put
//                     (and serve as neighbours and interpolation anchors).
//   rays              ITERATIVE: even, >= 2 (default 16).
//   iterations        ITERATIVE: 0 (default) until converged, else exactly
//                     this many passes.
//   convergence       ITERATIVE until converged: > 0 (default 0.01, a
//                     fraction of each node's radius).
//   max_passes        ITERATIVE until converged: >= 1 (default 100).
//   z_score_limit     SQEM: > 0 (default 1.96).
//   update_radii      default on: radii from the method as above.
//   protect_branching_zones  default off.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for a node listed
// twice or a parameter out of range (BAD_PARAMETER). The report lists the
// nodes with no answer, with figures "recentred", "no_answer", "protected",
// "mean_shift" and "max_shift" (model units), and "passes" (the passes made).
// Cost: per node and pass, `rays` ray casts (ITERATIVE) or one plane section
// (and for SQEM, without section normals, one closest-point query per point),
// per plane of the node; O(k) nodes touched for k given. The mesh's index is
// used, never built.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

enum class RecenterMethod { kIterative, kEllipseFit, kSqem, kCuttingPlane };

struct RecenterParams {
  RecenterMethod method = RecenterMethod::kIterative;
  std::vector<NodeId> nodes;    // empty: all nodes
  int rays = 16;                // ITERATIVE: ray directions per plane, even
  int iterations = 0;           // ITERATIVE: passes; 0 until converged
  double convergence = 0.01;    // ITERATIVE: stop below this x radius
  int max_passes = 100;         // ITERATIVE: cap when converging
  double z_score_limit = 1.96;  // SQEM: outlier filter
  bool update_radii = true;
  bool protect_branching_zones = false;
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> Recenter(const Skeleton& s, const RecenterParams& p,
                            const SurfaceQuery& surface);

}  // namespace skeletonlab::ops
