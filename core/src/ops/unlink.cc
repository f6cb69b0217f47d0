#include "skeletonlab/ops/unlink.h"

#include "skeletonlab/edit/connectivity.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> UnlinkNodes(const Skeleton& s, const UnlinkParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctPair(p.a, p.b, "unlink"));
  SKL_RETURN_IF_ERROR(RequireLinked(s, p.a, p.b));
  EditBuilder b(s);
  b.RemoveLink(p.a, p.b);
  OpResult out;
  out.edit = b.Finish();
  if (Status st = CheckNoSplit(s, out.edit); !st.ok())
    return Status::FailedPrecondition("unlinking nodes " + ToString(p.a) + " and " + ToString(p.b) +
                                      " would split the skeleton: no other path joins them")
        .WithReason("WOULD_SPLIT")
        .WithNodes({p.a, p.b});
  out.report.summary = "unlinked nodes " + ToString(p.a) + " and " + ToString(p.b);
  out.report.nodes = {p.a, p.b};
  return out;
}

}  // namespace skeletonlab::ops
