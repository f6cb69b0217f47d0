#include "doc_test_edits.h"

#include <vector>

#include "skeletonlab/edit/connectivity.h"
#include "skeletonlab/edit/edit_builder.h"

namespace skeletonlab::testing {

Edit MoveEdit(const Skeleton& s, NodeId id, const Vec3& d) {
  EditBuilder b(s);
  b.SetPosition(id, b.Get(id).position + d);
  return b.Finish();
}

Edit SetRadiusEdit(const Skeleton& s, NodeId id, double radius) {
  EditBuilder b(s);
  b.SetRadius(id, radius);
  return b.Finish();
}

Edit AddLeafEdit(const Skeleton& s, NodeId anchor, const Vec3& offset) {
  EditBuilder b(s);
  const Node& a = b.Get(anchor);
  NodeId n = b.AddNode(a.position + offset, a.radius);
  b.AddLink(anchor, n);
  return b.Finish();
}

Edit RemoveNodeEdit(const Skeleton& s, NodeId id) {
  EditBuilder b(s);
  std::vector<NodeId> nb(s.Neighbors(id).begin(), s.Neighbors(id).end());
  b.RemoveNode(id);
  if (nb.size() == 2 && !b.HasLink(nb[0], nb[1])) b.AddLink(nb[0], nb[1]);
  return b.Finish();
}

Edit LinkEdit(const Skeleton& s, NodeId a, NodeId b_id) {
  EditBuilder b(s);
  b.AddLink(a, b_id);
  return b.Finish();
}

Edit UnlinkEdit(const Skeleton& s, NodeId a, NodeId b_id) {
  EditBuilder b(s);
  b.RemoveLink(a, b_id);
  return b.Finish();
}

Edit ArticulationEdit(const Skeleton& s, NodeId id, bool on) {
  EditBuilder b(s);
  b.SetArticulation(id, on);
  return b.Finish();
}

Edit MidpointEdit(const Skeleton& s, NodeId a, NodeId c) {
  EditBuilder b(s);
  const Node& na = s.Get(a);
  const Node& nc = s.Get(c);
  NodeId m = b.AddNode((na.position + nc.position) / 2, (na.radius + nc.radius) / 2);
  b.RemoveLink(a, c);
  b.AddLink(a, m);
  b.AddLink(m, c);
  return b.Finish();
}

std::optional<Edit> RandomEdit(const Skeleton& s, std::mt19937& rng, std::string* op) {
  if (s.empty()) return std::nullopt;
  std::vector<NodeId> ids = s.SortedIds();
  auto pick = [&]() {
    return ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)];
  };
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  NodeId n = pick();
  switch (std::uniform_int_distribution<int>(0, 8)(rng)) {
    case 0:
    case 1:
      *op = "move";
      return MoveEdit(s, n, Vec3(unit(rng), unit(rng), unit(rng)));
    case 2:
      *op = "set-radius";
      return SetRadiusEdit(s, n, 0.1 + (unit(rng) + 1.0));
    case 3:
      *op = "add-node";
      return AddLeafEdit(s, n, Vec3(unit(rng), unit(rng), 1.0));
    case 4: {
      *op = "remove";
      if (s.NodeCount() < 4 || s.Degree(n) > 2) return std::nullopt;
      Edit e = RemoveNodeEdit(s, n);
      if (!CheckNoSplit(s, e).ok()) return std::nullopt;
      return e;
    }
    case 5: {
      *op = "articulation";
      if (s.Degree(n) != 2) return std::nullopt;
      return ArticulationEdit(s, n, !s.Get(n).articulation);
    }
    case 6: {
      *op = "link";
      NodeId m = pick();
      if (m == n || s.HasLink(n, m)) return std::nullopt;
      return LinkEdit(s, n, m);
    }
    case 7: {
      *op = "unlink";
      if (s.Degree(n) == 0) return std::nullopt;
      auto nb = s.Neighbors(n);
      NodeId m = nb[std::uniform_int_distribution<std::size_t>(0, nb.size() - 1)(rng)];
      Edit e = UnlinkEdit(s, n, m);
      if (!CheckNoSplit(s, e).ok()) return std::nullopt;
      return e;
    }
    default: {
      *op = "midpoint";
      if (s.Degree(n) == 0) return std::nullopt;
      NodeId m = s.Neighbors(n)[0];
      return MidpointEdit(s, n, m);
    }
  }
}

}  // namespace skeletonlab::testing
