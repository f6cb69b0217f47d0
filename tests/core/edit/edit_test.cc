#include "skeletonlab/edit/edit.h"

#include <gtest/gtest.h>

#include <random>

#include "skeletonlab/graph/validate.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

Node MakeNode(std::uint64_t id, double x, double r = 0.25) {
  Node n;
  n.id = NodeId{id};
  n.position = Vec3(x, 0, 0);
  n.radius = r;
  return n;
}

// Extends the chain 0-1-2 with node 3 linked to 2.
Edit ExtendChain() {
  Edit e;
  e.added_nodes.push_back(MakeNode(3, 3));
  e.added_links.push_back(MakeLink(NodeId{2}, NodeId{3}));
  e.next_id = NodeId{4};
  return e;
}

TEST(EditTest, ApplyAndInverseRoundTrip) {
  Skeleton s = MakeChain(3);
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, ExtendChain(), &after));
  EXPECT_EQ(after.NodeCount(), 4u);
  EXPECT_TRUE(after.HasLink(NodeId{2}, NodeId{3}));
}

TEST(EditTest, InverseKeepsIdsConsumed) {
  Skeleton s = MakeChain(3);
  Edit e = ExtendChain();
  ASSERT_OK(Apply(e, &s));
  ASSERT_OK(Apply(Inverse(e), &s));
  EXPECT_EQ(s.NodeCount(), 3u);
  EXPECT_EQ(s.next_id(), NodeId{4});  // id 3 is never given again
}

TEST(EditTest, StaleEditIsRefusedAndChangesNothing) {
  Skeleton s = MakeChain(3);
  Edit change;
  Node before = s.Get(NodeId{1});
  Node after = before;
  after.position.y() = 5;
  change.changed_nodes.push_back({before, after});
  ASSERT_OK(Apply(change, &s));
  Skeleton snapshot = s;
  Status again = Apply(change, &s);  // node 1 no longer holds `before`
  EXPECT_CODE(again, kFailedPrecondition);
  EXPECT_EQ(again.reason(), "STALE");
  EXPECT_EQ(again.nodes(), std::vector<NodeId>{NodeId{1}});
  EXPECT_TRUE(s == snapshot);
}

TEST(EditTest, MalformedEditsAreRefused) {
  Skeleton s = MakeChain(3);
  Skeleton snapshot = s;
  Edit self;
  self.added_links.push_back(Link{NodeId{1}, NodeId{1}});
  EXPECT_CODE(Apply(self, &s), kInvalidArgument);
  Edit twice = ExtendChain();
  twice.added_nodes.push_back(MakeNode(3, 3));
  EXPECT_CODE(Apply(twice, &s), kInvalidArgument);
  Edit nan = ExtendChain();
  nan.added_nodes[0].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_CODE(Apply(nan, &s), kInvalidArgument);
  Edit dangling;
  dangling.added_links.push_back(MakeLink(NodeId{0}, NodeId{42}));
  EXPECT_CODE(Apply(dangling, &s), kFailedPrecondition);
  Edit keeps_links;  // removes node 2 without its link
  keeps_links.removed_nodes.push_back(s.Get(NodeId{2}));
  EXPECT_CODE(Apply(keeps_links, &s), kFailedPrecondition);
  EXPECT_TRUE(s == snapshot);
}

TEST(EditTest, ArticulationMustStayOnAJoint) {
  Skeleton s = MakeChain(3);
  Node mid = s.Get(NodeId{1});
  Node flagged = mid;
  flagged.articulation = true;
  Edit flag;
  flag.changed_nodes.push_back({mid, flagged});
  ASSERT_OK(Apply(flag, &s));
  // Adding a third link to the articulation without clearing the flag is refused.
  Edit grow;
  grow.added_nodes.push_back(MakeNode(3, 1));
  grow.added_links.push_back(MakeLink(NodeId{1}, NodeId{3}));
  Status st = Apply(grow, &s);
  EXPECT_CODE(st, kFailedPrecondition);
  EXPECT_EQ(st.reason(), "NOT_A_JOINT");
  // With the flag cleared in the same edit it applies.
  grow.changed_nodes.push_back({flagged, mid});
  EXPECT_TRUE(ApplyValidateUndo(s, grow));
}

TEST(EditTest, ComposeEqualsSequentialApplication) {
  Skeleton s = MakeChain(3);
  Edit first = ExtendChain();
  Skeleton mid = Applied(s, first);
  Edit second;
  Node n3 = mid.Get(NodeId{3});
  Node moved = n3;
  moved.position.z() = 2;
  second.changed_nodes.push_back({n3, moved});
  second.removed_links.push_back(MakeLink(NodeId{0}, NodeId{1}));
  second.removed_nodes.push_back(mid.Get(NodeId{0}));
  Skeleton sequential = Applied(mid, second);
  Edit both = Compose(first, second);
  EXPECT_EQ(both.added_nodes.size(), 1u);  // node 3 added with its final value
  EXPECT_EQ(both.added_nodes[0], moved);
  EXPECT_TRUE(both.changed_nodes.empty());
  Skeleton composed = Applied(s, both);
  EXPECT_TRUE(composed == sequential) << Skeleton::Describe(composed, sequential);
  EXPECT_TRUE(ApplyValidateUndo(s, both));
}

TEST(EditTest, ComposeDropsWhatCancelsOut) {
  Skeleton s = MakeChain(3);
  Edit add = ExtendChain();
  Edit remove = Inverse(add);
  Edit nothing = Compose(add, remove);
  EXPECT_TRUE(nothing.empty());
  EXPECT_EQ(nothing.next_id, NodeId{4});
}

TEST(EditTest, TouchedNodesAndSummary) {
  Edit e = ExtendChain();
  EXPECT_EQ(TouchedNodes(e), (std::vector<NodeId>{NodeId{2}, NodeId{3}}));
  EXPECT_EQ(Summary(e), "+1 node, +1 link");
  EXPECT_EQ(Summary(Edit{}), "no change");
}

// A random edit that applies to `s`: a few of add-leaf, remove-leaf, move,
// re-link and flag changes, composed.
Edit RandomEdit(const Skeleton& s, std::mt19937& rng) {
  Skeleton work = s;
  Edit total;
  std::uniform_int_distribution<int> steps(1, 4), kind(0, 5);
  std::uniform_real_distribution<double> coord(-5, 5);
  int n = steps(rng);
  for (int i = 0; i < n; ++i) {
    std::vector<NodeId> ids = work.SortedIds();
    Edit e;
    if (ids.empty()) {
      Node fresh;
      fresh.id = work.next_id();
      fresh.radius = 1;
      e.added_nodes.push_back(fresh);
      e.next_id = NodeId{Value(fresh.id) + 1};
    } else {
      NodeId pick = ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)];
      const Node& cur = work.Get(pick);
      switch (kind(rng)) {
        case 0: {  // add a leaf
          Node fresh;
          fresh.id = work.next_id();
          fresh.position = Vec3(coord(rng), coord(rng), coord(rng));
          fresh.radius = 0.5;
          e.added_nodes.push_back(fresh);
          e.added_links.push_back(MakeLink(pick, fresh.id));
          e.next_id = NodeId{Value(fresh.id) + 1};
          if (cur.articulation) {
            Node cleared = cur;
            cleared.articulation = false;
            e.changed_nodes.push_back({cur, cleared});
          }
          break;
        }
        case 1: {  // remove a leaf or isolated node
          if (work.Degree(pick) > 1) break;
          for (NodeId nb : work.Neighbors(pick)) {
            e.removed_links.push_back(MakeLink(pick, nb));
            const Node& other = work.Get(nb);
            if (other.articulation) {
              Node cleared = other;
              cleared.articulation = false;
              e.changed_nodes.push_back({other, cleared});
            }
          }
          e.removed_nodes.push_back(cur);
          break;
        }
        case 2:
        case 3: {  // move and resize
          Node moved = cur;
          moved.position += Vec3(coord(rng), coord(rng), coord(rng));
          moved.radius = std::abs(coord(rng));
          e.changed_nodes.push_back({cur, moved});
          break;
        }
        case 4: {  // toggle articulation on a joint
          if (work.Degree(pick) != 2) break;
          Node flipped = cur;
          flipped.articulation = !cur.articulation;
          e.changed_nodes.push_back({cur, flipped});
          break;
        }
        case 5: {  // link to another node not linked yet, when neither is flagged
          NodeId other = ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)];
          if (other == pick || work.HasLink(pick, other) || cur.articulation ||
              work.Get(other).articulation)
            break;
          e.added_links.push_back(MakeLink(pick, other));
          break;
        }
      }
    }
    Status st = Apply(e, &work);
    EXPECT_TRUE(st.ok()) << st.ToString();
    total = Compose(total, e);
  }
  return total;
}

TEST(EditTest, RandomEditsUndoneInReverseOrderRestoreTheOriginal) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    Skeleton original = MakeRandomTree(30, seed);
    Skeleton s = original;
    std::vector<Edit> done;
    for (int i = 0; i < 60; ++i) {
      Edit e = RandomEdit(s, rng);
      ASSERT_OK(Apply(e, &s));
      ASSERT_OK(Validate(s));
      done.push_back(e);
    }
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      ASSERT_OK(Apply(Inverse(*it), &s));
      ASSERT_OK(Validate(s));
    }
    EXPECT_TRUE(s == original) << "seed " << seed << "\n" << Skeleton::Describe(original, s);
    // Composing them all gives one edit with the same effect, and its inverse.
    Skeleton again = original;
    Edit all;
    for (const Edit& e : done) all = Compose(all, e);
    Skeleton seq = original;
    for (const Edit& e : done) ASSERT_OK(Apply(e, &seq));
    ASSERT_OK(Apply(all, &again));
    EXPECT_TRUE(again == seq) << Skeleton::Describe(again, seq);
    ASSERT_OK(Apply(Inverse(all), &again));
    EXPECT_TRUE(again == original);
  }
}

}  // namespace
}  // namespace skeletonlab
