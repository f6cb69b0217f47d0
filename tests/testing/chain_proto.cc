#include "testing/chain_proto.h"

namespace skeletonlab::testing {

::skeletonlab::v1::Skeleton ChainProto(int n, double radius) {
  ::skeletonlab::v1::Skeleton s;
  s.mutable_nodes()->Reserve(n);
  s.mutable_links()->Reserve(n);
  for (int i = 0; i < n; ++i) {
    ::skeletonlab::v1::Node* node = s.add_nodes();
    node->set_id(i);
    node->mutable_position()->set_x(i);
    node->set_radius(radius);
    if (i > 0) {
      ::skeletonlab::v1::Link* l = s.add_links();
      l->set_a(i - 1);
      l->set_b(i);
    }
  }
  s.set_next_id(n);
  return s;
}

}  // namespace skeletonlab::testing
