#include "skeletonlab/ops/slide.h"

#include <algorithm>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"
#include "skeletonlab/text/counted.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Slide(const Skeleton& s, const SlideParams& p) {
  if (Status st = RequireFinite(p.t, "t"); !st.ok()) return std::move(st).WithNodes({p.joint});
  if (p.t < 0 || p.t > 1)
    return Status::InvalidArgument("t must be in [0, 1], got " + std::to_string(p.t))
        .WithReason("OUT_OF_RANGE")
        .WithNodes({p.joint});
  SKL_RETURN_IF_ERROR(RequireNodes(s, std::span<const NodeId>(&p.joint, 1)));
  if (s.Degree(p.joint) != 2)
    return Status::FailedPrecondition("node " + ToString(p.joint) + " is not a joint (it has " +
                                      Counted(s.Degree(p.joint), "link", "links") + ")")
        .WithReason("NOT_A_JOINT")
        .WithNodes({p.joint});
  std::span<const NodeId> nb = s.Neighbors(p.joint);
  NodeId lo = std::min(nb[0], nb[1]), hi = std::max(nb[0], nb[1]);
  const Vec3& a = s.Get(lo).position;
  const Vec3& c = s.Get(hi).position;
  EditBuilder b(s);
  b.SetPosition(p.joint, (1 - p.t) * a + p.t * c);
  OpResult out;
  out.edit = b.Finish();
  out.report.summary = "slid node " + ToString(p.joint) + " to t = " + std::to_string(p.t) +
                       " between nodes " + ToString(lo) + " and " + ToString(hi);
  out.report.nodes = {p.joint};
  out.report.values = {{"t", p.t}};
  return out;
}

}  // namespace skeletonlab::ops
