#include "skeletonlab/ops/merge.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Merge(const Skeleton& s, const MergeParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctPair(p.a, p.b, "merge"));
  const NodeId both[] = {p.a, p.b};
  SKL_RETURN_IF_ERROR(RequireNodes(s, both));
  if (s.HasLink(p.a, p.b))
    return Status::FailedPrecondition("nodes " + ToString(p.a) + " and " + ToString(p.b) +
                                      " are linked; merge joins nodes that are not")
        .WithReason("ALREADY_LINKED")
        .WithNodes({p.a, p.b});
  const Node a = s.Get(p.a);
  const Node& b = s.Get(p.b);
  EditBuilder builder(s);
  MergeInto(builder, p.a, p.b);
  if (p.position == MergePosition::kMidpoint) {
    Node merged = builder.Get(p.a);
    merged.position = 0.5 * (a.position + b.position);
    merged.radius = 0.5 * (a.radius + b.radius);
    builder.SetNode(merged);
  }
  OpResult out;
  out.edit = builder.Finish();
  out.report.summary = "merged node " + ToString(p.b) + " into node " + ToString(p.a);
  out.report.nodes = {p.a, p.b};
  return out;
}

}  // namespace skeletonlab::ops
