#include "skeletonlab/graph/validate.h"

#include <algorithm>
#include <vector>

namespace skeletonlab {

Status Validate(const Skeleton& s) {
  Status bad;
  std::size_t half_links = 0;
  s.ForEachNode([&](const Node& n) {
    if (!bad.ok()) return;
    if (Value(n.id) >= Value(s.next_id())) {
      bad = Status::Internal("node " + ToString(n.id) + " is not below next_id " +
                             ToString(s.next_id()))
                .WithNodes({n.id});
      return;
    }
    Status values = ValidateNodeValues(n);
    if (!values.ok()) {
      bad = Status::Internal(values.message()).WithNodes({n.id});
      return;
    }
    std::span<const NodeId> nb = s.Neighbors(n.id);
    if (n.articulation && nb.size() != 2) {
      bad = Status::Internal("node " + ToString(n.id) + " is an articulation with " +
                             std::to_string(nb.size()) + " links")
                .WithNodes({n.id});
      return;
    }
    std::vector<NodeId> sorted(nb.begin(), nb.end());
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      NodeId m = sorted[i];
      if (i > 0 && sorted[i - 1] == m) {
        bad = Status::Internal("link " + ToString(MakeLink(n.id, m)) + " is listed twice")
                  .WithNodes({n.id, m});
        return;
      }
      if (m == n.id) {
        bad = Status::Internal("node " + ToString(n.id) + " is linked to itself").WithNodes({m});
        return;
      }
      if (!s.Contains(m)) {
        bad = Status::Internal("node " + ToString(n.id) + " links to missing node " +
                               ToString(m))
                  .WithNodes({n.id, m});
        return;
      }
      std::span<const NodeId> back = s.Neighbors(m);
      if (std::find(back.begin(), back.end(), n.id) == back.end()) {
        bad = Status::Internal("link " + ToString(MakeLink(n.id, m)) +
                               " is listed from one end only")
                  .WithNodes({n.id, m});
        return;
      }
    }
    half_links += nb.size();
  });
  if (!bad.ok()) return bad;
  if (half_links != 2 * s.LinkCount())
    return Status::Internal("link count " + std::to_string(s.LinkCount()) + " does not match " +
                            std::to_string(half_links / 2) + " stored links");
  return Status::Ok();
}

}  // namespace skeletonlab
