#include "skeletonlab/ops/link.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> LinkNodes(const Skeleton& s, const LinkParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctPair(p.a, p.b, "link"));
  const NodeId both[] = {p.a, p.b};
  SKL_RETURN_IF_ERROR(RequireNodes(s, both));
  if (s.HasLink(p.a, p.b))
    return Status::FailedPrecondition("nodes " + ToString(p.a) + " and " + ToString(p.b) +
                                      " are already linked")
        .WithReason("ALREADY_LINKED")
        .WithNodes({p.a, p.b});
  EditBuilder b(s);
  b.AddLink(p.a, p.b);
  OpResult out;
  out.edit = b.Finish();
  out.report.summary = "linked nodes " + ToString(p.a) + " and " + ToString(p.b);
  out.report.nodes = {p.a, p.b};
  return out;
}

}  // namespace skeletonlab::ops
