#include "skeletonlab/ops/common.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace skeletonlab::ops {

std::string JoinIds(std::span<const NodeId> ids) {
  std::string out;
  for (NodeId id : ids) {
    if (!out.empty()) out += ", ";
    out += ToString(id);
  }
  return out;
}

Status RequireNodes(const Skeleton& s, std::span<const NodeId> ids) {
  // O(k) for k ids: a hash set removes repeats (a request may name millions of
  // unknown ids; a linear search per id made that O(k^2)).
  std::vector<NodeId> missing;
  std::unordered_set<NodeId> seen;
  for (NodeId id : ids)
    if (!s.Contains(id) && seen.insert(id).second) missing.push_back(id);
  if (missing.empty()) return Status::Ok();
  // The message names the first few; the error detail carries them all.
  constexpr std::size_t kNamed = 20;
  std::string message = (missing.size() == 1 ? "unknown node " : "unknown nodes ") +
                        JoinIds(std::span<const NodeId>(missing).first(
                            std::min(kNamed, missing.size())));
  if (missing.size() > kNamed)
    message += " and " + std::to_string(missing.size() - kNamed) + " more";
  return Status::NotFound(std::move(message)).WithReason("UNKNOWN_NODE").WithNodes(missing);
}

Status RequireDistinctNonEmpty(std::span<const NodeId> ids, const char* what) {
  if (ids.empty())
    return Status::InvalidArgument(std::string("no ") + what + " given").WithReason("EMPTY");
  std::vector<NodeId> sorted(ids.begin(), ids.end());
  std::sort(sorted.begin(), sorted.end());
  auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    return Status::InvalidArgument(std::string(what) + " lists node " + ToString(*dup) + " twice")
        .WithReason("DUPLICATE")
        .WithNodes({*dup});
  return Status::Ok();
}

Status RequireDistinctPair(NodeId a, NodeId b, const char* what) {
  if (a != b) return Status::Ok();
  return Status::InvalidArgument(std::string(what) + " needs two distinct nodes, got node " +
                                 ToString(a) + " twice")
      .WithReason("SAME_NODE")
      .WithNodes({a});
}

Status RequireLinked(const Skeleton& s, NodeId a, NodeId b) {
  std::vector<NodeId> both{a, b};
  SKL_RETURN_IF_ERROR(RequireNodes(s, both));
  if (!s.HasLink(a, b))
    return Status::FailedPrecondition("nodes " + ToString(a) + " and " + ToString(b) +
                                      " are not linked")
        .WithReason("NOT_LINKED")
        .WithNodes({a, b});
  return Status::Ok();
}

StatusOr<Branch> RequireBranch(const Skeleton& s, Link reference) {
  std::vector<NodeId> both{reference.a, reference.b};
  SKL_RETURN_IF_ERROR(RequireNodes(s, both));
  return BranchByName(s, reference);
}

Status RequireFinite(const Vec3& v, const char* what) {
  if (v.allFinite()) return Status::Ok();
  return Status::InvalidArgument(std::string(what) + " is not finite").WithReason("NON_FINITE");
}

Status RequireFinite(double x, const char* what) {
  if (std::isfinite(x)) return Status::Ok();
  return Status::InvalidArgument(std::string(what) + " is not finite").WithReason("NON_FINITE");
}

std::vector<NodeId> SortedUnique(std::vector<NodeId> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::uint32_t NewNodeType(const Node& a, const Node& b) {
  if (a.type == b.type) return a.type;
  if (a.type == kSomaType && b.type != kUndefinedType) return b.type;
  return a.type;
}

void MergeInto(EditBuilder& builder, NodeId a, NodeId b) {
  SKL_CHECK(a != b && builder.Contains(a) && builder.Contains(b));
  std::vector<NodeId> inherited(builder.Neighbors(b).begin(), builder.Neighbors(b).end());
  // `a` keeps its type, or takes b's when it has none, and gains b's tags.
  Node merged = builder.Get(a);
  const Node& gone = builder.Get(b);
  if (merged.type == kUndefinedType) merged.type = gone.type;
  for (const std::string& t : gone.tags.items())
    if (merged.tags.size() < kMaxTagsPerNode) merged.tags.insert(t);
  if (!(merged == builder.Get(a))) builder.SetNode(merged);
  builder.RemoveNode(b);
  for (NodeId n : inherited)
    if (n != a && !builder.HasLink(a, n)) builder.AddLink(a, n);
}

}  // namespace skeletonlab::ops
