// Node annotations (docs/architecture.md, "Types, tags and locks"): set-type,
// tag / untag, lock / unlock. Each changes only the annotations of the nodes it
// names, never their geometry or links, so it is allowed on locked nodes; each
// is one revision and one undo step.
//
// Parameters: `nodes` (distinct, at least one), and the type or the tag.
// Nodes that already hold the requested value are left out of the edit; the
// report names the nodes that changed.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for an empty or repeated
// node list, for a tag that is not valid (ValidateTag, reason BAD_TAG), and
// when tagging would give a node more than kMaxTagsPerNode tags (reason
// TOO_MANY_TAGS, naming the nodes).
// REQUIRES: nothing; every input is checked. Cost O(k log k) for k nodes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct SetTypeParams {
  std::vector<NodeId> nodes;
  std::uint32_t type = kUndefinedType;
};
StatusOr<OpResult> SetType(const Skeleton& s, const SetTypeParams& p);

struct TagParams {
  std::vector<NodeId> nodes;
  std::string tag;
  bool add = true;  // false: untag
};
StatusOr<OpResult> SetTag(const Skeleton& s, const TagParams& p);

struct LockParams {
  std::vector<NodeId> nodes;
  bool locked = true;  // false: unlock
};
StatusOr<OpResult> SetLock(const Skeleton& s, const LockParams& p);

}  // namespace skeletonlab::ops
