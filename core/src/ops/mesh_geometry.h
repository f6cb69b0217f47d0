// Internal to the mesh operations (recenter, check): the local skeletal
// direction of a node and the plane it defines (paper section 4.4.2), and the
// pieces of a plane section the recentering methods use.
#pragma once

#include <functional>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/surface_query.h"

namespace skeletonlab::ops::mesh_internal {

// Where a node is now (operations that iterate move nodes before they write
// the edit).
using PositionOf = std::function<const Vec3&(NodeId)>;

// The unit normals of the planes P_i through node `id` (paper 4.4.2): a leaf
// has one, the direction from its neighbour to it; a joint one, the sum of the
// unit directions previous->node and node->next (the first direction when
// they cancel); a branching node one per incident link, node->neighbour (the
// plane of that incident branch). Links of zero length give no direction; an
// isolated node none. REQUIRES: s.Contains(id).
std::vector<Vec3> PlaneNormals(const Skeleton& s, NodeId id, const PositionOf& position);

// An orthonormal basis (u, v) of the plane with unit normal n, u x v = n.
void PlaneBasis(const Vec3& n, Vec3* u, Vec3* v);

// The curve of `curves` nearest to p (distance to its polyline, closing
// segment included when closed); nullptr when there is none.
const SectionCurve* ClosestCurve(const std::vector<SectionCurve>& curves, const Vec3& p);

// Every vertex of the curve and the midpoint of every segment (the point set R
// of the paper).
std::vector<Vec3> VerticesAndMidpoints(const SectionCurve& curve);

// Area centroid and area of a closed curve projected on the plane with unit
// normal n. False for an open curve or a zero area.
bool AreaCentroid(const SectionCurve& curve, const Vec3& n, Vec3* centroid, double* area);

}  // namespace skeletonlab::ops::mesh_internal
