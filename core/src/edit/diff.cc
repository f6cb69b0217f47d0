#include "skeletonlab/edit/diff.h"

#include <algorithm>

namespace skeletonlab {

Edit Diff(const Skeleton& from, const Skeleton& to) {
  Edit e;
  from.ForEachNode([&](const Node& n) {
    const Node* t = to.Find(n.id);
    if (t == nullptr) {
      e.removed_nodes.push_back(n);
    } else if (!(*t == n)) {
      e.changed_nodes.push_back({n, *t});
    }
  });
  to.ForEachNode([&](const Node& n) {
    if (!from.Contains(n.id)) e.added_nodes.push_back(n);
  });
  from.ForEachLink([&](Link l) {
    if (!to.HasLink(l.a, l.b)) e.removed_links.push_back(l);
  });
  to.ForEachLink([&](Link l) {
    if (!from.HasLink(l.a, l.b)) e.added_links.push_back(l);
  });
  NodeId next = std::max(from.next_id(), to.next_id());
  if (next != from.next_id()) e.next_id = next;
  Normalize(&e);
  return e;
}

}  // namespace skeletonlab
