// Regression (docs/architecture.md, "The original tool's defects"): batches
// were not undoable in the original tool. A batch is the composition of its
// operations' edits, each computed on the result of the previous one; the
// composed edit must apply, validate and undo exactly.
#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "skeletonlab/ops/articulation.h"
#include "skeletonlab/ops/copy.h"
#include "skeletonlab/ops/merge.h"
#include "skeletonlab/ops/midpoint.h"
#include "skeletonlab/ops/move.h"
#include "skeletonlab/ops/paste.h"
#include "skeletonlab/ops/remove_nodes.h"
#include "skeletonlab/ops/set_radius.h"
#include "skeletonlab/ops/transform.h"
#include "skeletonlab/ops/unlink.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

TEST(NodeOpsBatchTest, ComposedBatchAppliesValidatesAndUndoesExactly) {
  const Skeleton original = MakeHuman();
  Skeleton current = original;
  Edit batch;
  auto step = [&](StatusOr<OpResult> r) {
    ASSERT_OK(r);
    batch = Compose(batch, r->edit);
    current = Applied(current, r->edit);
  };
  step(ops::Move(current, {Ids({0, 1}), Vec3(0, 0.5, 0)}, nullptr));
  ops::TransformParams t;
  t.nodes = Ids({3, 4, 5});
  t.rotation = ops::RotationSpec::AxisAngle(Vec3(0, 0, 1), 0.5);
  t.pivot = Vec3(0, 5, 0);
  step(ops::Transform(current, t));
  step(ops::SetRadius(current, {Ids({9, 10}), ops::RadiusMode::kScale, 0.5}));
  step(ops::SetArticulation(current, {Ids({12}), false}));
  step(ops::Midpoint(current, {NodeId{9}, NodeId{10}}));  // node 17
  step(ops::SetArticulation(current, {Ids({17}), true}));
  step(ops::Merge(current, {NodeId{5}, NodeId{13}, ops::MergePosition::kMidpoint}));
  step(ops::UnlinkNodes(current, {NodeId{4}, NodeId{5}}));  // the merge made a loop
  StatusOr<ops::Clipboard> clip = ops::Copy(current, {Ids({6, 7, 8}), NodeId{6}});
  ASSERT_OK(clip);
  ops::PasteParams paste;
  paste.clipboard = *clip;
  paste.destination = NodeId{0};
  step(ops::Paste(current, paste));
  step(ops::RemoveNodes(current, {Ids({16, 17}), ops::BranchingPolicy::Detach()}));

  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(original, batch, &after));
  EXPECT_TRUE(after == current) << Skeleton::Describe(after, current);
}

}  // namespace
}  // namespace skeletonlab
