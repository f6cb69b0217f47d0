#include "skeletonlab/graph/validate.h"

#include <gtest/gtest.h>

#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

TEST(ValidateTest, HandMadeSkeletonsAreValid) {
  for (const NamedSkeleton& ns : HandMadeSkeletons()) EXPECT_OK(Validate(ns.skeleton));
}

TEST(ValidateTest, ArticulationOnlyOnJoints) {
  Skeleton s = MakeChain(3);
  Node leaf = s.Get(NodeId{0});
  leaf.articulation = true;
  s.SetNode(leaf);
  EXPECT_CODE(Validate(s), kInternal);
  leaf.articulation = false;
  s.SetNode(leaf);
  Node joint = s.Get(NodeId{1});
  joint.articulation = true;
  s.SetNode(joint);
  EXPECT_OK(Validate(s));
}

TEST(ValidateTest, NonFiniteValuesAreCaught) {
  Skeleton s = MakeChain(2);
  Node n = s.Get(NodeId{1});
  n.radius = -0.5;
  s.SetNode(n);  // SetNode trusts its caller; Validate does not.
  EXPECT_CODE(Validate(s), kInternal);
}

}  // namespace
}  // namespace skeletonlab
