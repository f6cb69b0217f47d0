#include "skeletonlab/edit/edit_builder.h"

#include <gtest/gtest.h>

#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

TEST(EditBuilderTest, MidpointAsAnExample) {
  Skeleton s = MakeChain(3);
  EditBuilder b(s);
  NodeId a{0}, c{1};
  NodeId m = b.AddNode(Vec3(0.5, 0, 0), 0.25);
  b.RemoveLink(a, c);
  b.AddLink(a, m);
  b.AddLink(m, c);
  EXPECT_EQ(b.Degree(m), 2u);
  EXPECT_FALSE(b.HasLink(a, c));
  EXPECT_TRUE(s.HasLink(a, c));  // the base is untouched
  Edit e = b.Finish();
  EXPECT_EQ(e.added_nodes.size(), 1u);
  EXPECT_EQ(e.removed_links, std::vector<Link>{MakeLink(a, c)});
  EXPECT_EQ(e.added_links.size(), 2u);
  EXPECT_EQ(e.next_id, NodeId{4});
  EXPECT_TRUE(ApplyValidateUndo(s, e));
}

TEST(EditBuilderTest, RemovingANodeRemovesItsLinksAndClearsFlags) {
  Skeleton s = MakeHuman();
  EditBuilder b(s);
  b.RemoveNode(NodeId{5});  // the left hand: elbow 4 becomes a leaf
  Edit e = b.Finish();
  ASSERT_EQ(e.changed_nodes.size(), 1u);
  EXPECT_EQ(e.changed_nodes[0].before.id, NodeId{4});
  EXPECT_TRUE(e.changed_nodes[0].before.articulation);
  EXPECT_FALSE(e.changed_nodes[0].after.articulation);
  EXPECT_TRUE(ApplyValidateUndo(s, e));
}

TEST(EditBuilderTest, ChangesThatCancelLeaveNoTrace) {
  Skeleton s = MakeChain(3);
  EditBuilder b(s);
  Vec3 p = s.Get(NodeId{1}).position;
  b.SetPosition(NodeId{1}, Vec3(9, 9, 9));
  b.SetPosition(NodeId{1}, p);
  b.RemoveLink(NodeId{0}, NodeId{1});
  b.AddLink(NodeId{0}, NodeId{1});
  EXPECT_TRUE(b.Finish().empty());
}

}  // namespace
}  // namespace skeletonlab

#include "skeletonlab/edit/diff.h"

namespace skeletonlab {
namespace {

TEST(DiffTest, TurnsOneSkeletonIntoAnother) {
  using namespace skeletonlab::testing;
  for (const NamedSkeleton& a : HandMadeSkeletons()) {
    for (const NamedSkeleton& b : HandMadeSkeletons()) {
      Skeleton s = a.skeleton;
      Edit d = Diff(a.skeleton, b.skeleton);
      Status st = Apply(d, &s);
      // Articulation flags may be invalid in the middle of nothing: Apply checks
      // the end state, which is b, a valid skeleton.
      ASSERT_TRUE(st.ok()) << a.name << " -> " << b.name << ": " << st.ToString();
      EXPECT_TRUE(s == b.skeleton) << a.name << " -> " << b.name;
    }
  }
}

TEST(EditBuilderTest, NewIdsPastTheLimitStayFreshAndTheEditIsRefused) {
  // A stored document from before the limit, whose next id is the largest one:
  // the second new node used to wrap around onto node 0 and abort in AddLink.
  Skeleton s = MakeChain(3);
  s.ReserveIdsBelow(NodeId{~std::uint64_t{0}});
  EditBuilder b(s);
  NodeId first = b.AddNode(Vec3(0, 1, 0), 1);
  b.AddLink(NodeId{0}, first);
  NodeId second = b.AddNode(Vec3(0, 2, 0), 1);
  b.AddLink(NodeId{0}, second);
  EXPECT_NE(first, second);
  for (NodeId id : {first, second}) EXPECT_FALSE(s.Contains(id)) << ToString(id);
  EXPECT_EQ(b.Degree(NodeId{0}), 3u);
  Edit e = b.Finish();
  EXPECT_OK(CheckApplicable(s, e));  // consistent, but past the limit:
  Status st = CheckIdRoom(e);
  EXPECT_CODE(st, kResourceExhausted);
  EXPECT_EQ(st.reason(), "IDS_EXHAUSTED");
}

TEST(EditBuilderTest, TheLastIdBelowTheLimitIsGivenThenTheEditIsRefused) {
  Skeleton s = MakeChain(2);
  s.ReserveIdsBelow(NodeId{kNodeIdLimit - 1});
  EditBuilder last(s);
  EXPECT_EQ(last.AddNode(Vec3::Zero(), 1), NodeId{kNodeIdLimit - 1});
  EXPECT_OK(CheckIdRoom(last.Finish()));
  EditBuilder past(s);
  past.AddNode(Vec3::Zero(), 1);
  past.AddNode(Vec3::Zero(), 1);
  Edit e = past.Finish();
  EXPECT_EQ(CheckIdRoom(e).reason(), "IDS_EXHAUSTED");
  EXPECT_EQ(CheckIdRoom(e).nodes(), std::vector<NodeId>{NodeId{kNodeIdLimit}});
}

TEST(EditBuilderTest, CheckIdRoomOfASkeleton) {
  Skeleton s = MakeChain(2);
  EXPECT_OK(CheckIdRoom(s));
  s.ReserveIdsBelow(NodeId{kNodeIdLimit});
  EXPECT_OK(CheckIdRoom(s));
  s.ReserveIdsBelow(NodeId{kNodeIdLimit + 1});
  EXPECT_EQ(CheckIdRoom(s).reason(), "IDS_EXHAUSTED");
  // The largest id does not wrap next_id() around to 0.
  Skeleton top;
  Node n;
  n.id = NodeId{~std::uint64_t{0}};
  ASSERT_OK(top.AddNode(n));
  EXPECT_EQ(top.next_id(), n.id);
  EXPECT_CODE(CheckIdRoom(top), kResourceExhausted);
}

}  // namespace
}  // namespace skeletonlab
