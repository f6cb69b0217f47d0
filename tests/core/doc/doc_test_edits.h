// Raw edits for the document tests, built with EditBuilder the way operations
// build theirs (the operations library is not a dependency of these tests).
#pragma once

#include <optional>
#include <random>
#include <string>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab::testing {

// Translates one node by `d`.
Edit MoveEdit(const Skeleton& s, NodeId id, const Vec3& d);
// Sets one node's radius.
Edit SetRadiusEdit(const Skeleton& s, NodeId id, double radius);
// A new node at anchor + offset, linked to the anchor, with the anchor's radius.
Edit AddLeafEdit(const Skeleton& s, NodeId anchor, const Vec3& offset);
// Removes a node: a leaf or isolated node goes; a joint goes and its two
// neighbours are linked (unless they already are); a branching node goes with
// its links (callers check the split rule when they need it).
Edit RemoveNodeEdit(const Skeleton& s, NodeId id);
Edit LinkEdit(const Skeleton& s, NodeId a, NodeId b);
Edit UnlinkEdit(const Skeleton& s, NodeId a, NodeId b);
// Sets or clears the articulation flag (on only makes sense on a joint).
Edit ArticulationEdit(const Skeleton& s, NodeId id, bool on);
// A new node at the midpoint of link a-b, replacing it by a-m, m-b.
Edit MidpointEdit(const Skeleton& s, NodeId a, NodeId b);

// A random applicable edit that does not split a component, or nullopt when
// the draw found none. `op` receives its name ("move", "radius", ...).
std::optional<Edit> RandomEdit(const Skeleton& s, std::mt19937& rng, std::string* op);

}  // namespace skeletonlab::testing
