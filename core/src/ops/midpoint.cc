#include "skeletonlab/ops/midpoint.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Midpoint(const Skeleton& s, const MidpointParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctPair(p.a, p.b, "midpoint"));
  SKL_RETURN_IF_ERROR(RequireLinked(s, p.a, p.b));
  const Node& a = s.Get(p.a);
  const Node& b = s.Get(p.b);
  EditBuilder builder(s);
  NodeId m = builder.AddNode(0.5 * (a.position + b.position), 0.5 * (a.radius + b.radius), false,
                             NewNodeType(a, b));
  builder.RemoveLink(p.a, p.b);
  builder.AddLink(p.a, m);
  builder.AddLink(m, p.b);
  OpResult out;
  out.edit = builder.Finish();
  out.report.summary =
      "added node " + ToString(m) + " between nodes " + ToString(p.a) + " and " + ToString(p.b);
  out.report.nodes = {m};
  return out;
}

}  // namespace skeletonlab::ops
