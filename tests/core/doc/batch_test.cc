#include "skeletonlab/doc/batch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "doc_test_edits.h"
#include "skeletonlab/doc/document.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/validate.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ::testing::HasSubstr;

constexpr NodeId N(std::uint64_t v) { return NodeId{v}; }

// Commands in the shape the server builds them: parameters bound, skeleton in.
BatchCommand AddLeaf(NodeId anchor) {
  return [anchor](const Skeleton& s) -> StatusOr<OpResult> {
    if (!s.Contains(anchor))
      return Status::NotFound("unknown node " + ToString(anchor))
          .WithReason("UNKNOWN_NODE")
          .WithNodes({anchor});
    OpResult r;
    r.edit = AddLeafEdit(s, anchor, Vec3(0, 0, 1));
    r.report.summary = "added a node";
    return r;
  };
}
// Moves the newest node (the one the previous command added, when there is one).
BatchCommand MoveNewest(Vec3 d) {
  return [d](const Skeleton& s) -> StatusOr<OpResult> {
    NodeId newest = s.SortedIds().back();
    OpResult r;
    r.edit = MoveEdit(s, newest, d);
    r.report.nodes = {newest};
    return r;
  };
}
BatchCommand Fail() {
  return [](const Skeleton& s) -> StatusOr<OpResult> {
    return Status::FailedPrecondition("not a joint").WithReason("NOT_A_JOINT").WithNodes({N(0)});
  };
}
BatchCommand Throw() {
  return [](const Skeleton&) -> StatusOr<OpResult> { throw std::runtime_error("boom"); };
}
// An edit that does not apply: removes a link that does not exist.
BatchCommand Stale() {
  return [](const Skeleton& s) -> StatusOr<OpResult> {
    OpResult r;
    r.edit.removed_links.push_back(MakeLink(N(0), N(3)));
    return r;
  };
}

TEST(BatchTest, EachCommandSeesThePreviousOnesAndTheEditsCompose) {
  Skeleton s = MakeChain(4);
  const Skeleton original = s;
  std::vector<BatchCommand> cmds = {AddLeaf(N(3)), MoveNewest(Vec3(1, 0, 0)), AddLeaf(N(4)),
                                    MoveNewest(Vec3(0, 2, 0))};
  StatusOr<BatchResult> r = RunBatch(&s, cmds);
  ASSERT_OK(r);
  ASSERT_EQ(r->reports.size(), 4u);
  EXPECT_EQ(r->reports[0].summary, "added a node");
  EXPECT_EQ(r->reports[1].nodes, (std::vector<NodeId>{N(4)}));
  EXPECT_EQ(r->reports[3].nodes, (std::vector<NodeId>{N(5)}));
  // One edit: two new nodes at their final positions.
  ASSERT_EQ(r->edit.added_nodes.size(), 2u);
  EXPECT_TRUE(r->edit.changed_nodes.empty());
  EXPECT_EQ(r->edit.added_nodes[0].position, Vec3(4, 0, 1));
  EXPECT_EQ(r->edit.added_nodes[1].position, Vec3(4, 2, 2));
  EXPECT_EQ(r->edit.next_id, N(6));
  EXPECT_OK(Validate(s));
  EXPECT_TRUE(s == Applied(original, r->edit));
  EXPECT_TRUE(ApplyValidateUndo(original, r->edit));
}

TEST(BatchTest, AFailingCommandRollsEverythingBack) {
  for (auto bad : {Fail(), Stale(), Throw(), BatchCommand()}) {
    Skeleton s = MakeChain(4);
    const Skeleton original = s;
    std::vector<BatchCommand> cmds = {AddLeaf(N(3)), MoveNewest(Vec3(1, 0, 0)), bad, AddLeaf(N(0))};
    StatusOr<BatchResult> r = RunBatch(&s, cmds);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(), HasSubstr("command 3 of 4: "));
    EXPECT_TRUE(s == original) << Skeleton::Describe(original, s);
  }
}

TEST(BatchTest, ErrorsKeepTheirDetails) {
  Skeleton s = MakeChain(4);
  std::vector<BatchCommand> cmds = {AddLeaf(N(3)), Fail()};
  Status st = ToStatus(RunBatch(&s, cmds));
  EXPECT_CODE(st, kFailedPrecondition);
  EXPECT_EQ(st.reason(), "NOT_A_JOINT");
  EXPECT_EQ(st.nodes(), std::vector<NodeId>{N(0)});
  EXPECT_EQ(st.message(), "command 2 of 2: not a joint");
  // A single command's error is its own: no "command 1 of 1".
  std::vector<BatchCommand> one = {Fail()};
  EXPECT_EQ(ToStatus(RunBatch(&s, one)).message(), "not a joint");
  std::vector<BatchCommand> throws = {Throw()};
  EXPECT_CODE(RunBatch(&s, throws), kInternal);
  EXPECT_CODE(RunBatch(&s, std::span<const BatchCommand>()), kInvalidArgument);
}

TEST(BatchTest, DocumentCommitsABatchAsOneRevisionAndOneStep) {
  Document doc(MakeChain(4));
  const Skeleton original = doc.skeleton();
  std::vector<BatchCommand> cmds = {AddLeaf(N(3)), MoveNewest(Vec3(1, 0, 0)), AddLeaf(N(1))};
  StatusOr<BatchCommit> c = doc.CommitBatch("alice", cmds, "batch");
  ASSERT_OK(c);
  EXPECT_TRUE(c->committed);
  EXPECT_EQ(c->revision, 1u);
  EXPECT_EQ(doc.revision(), 1u);
  EXPECT_EQ(c->reports.size(), 3u);
  EXPECT_TRUE(doc.skeleton() == Applied(original, c->edit));
  ASSERT_EQ(doc.History("alice")->undo.size(), 1u);
  EXPECT_EQ(doc.History("alice")->undo.back().edit, c->edit);
  EXPECT_EQ(doc.History("alice")->undo.back().op, "batch");
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_TRUE(doc.skeleton() == original);
}

TEST(BatchTest, DocumentBatchFailureCommitsNothing) {
  Document doc(MakeChain(4));
  const Skeleton original = doc.skeleton();
  std::vector<BatchCommand> cmds = {AddLeaf(N(3)), AddLeaf(N(77))};
  Status st = ToStatus(doc.CommitBatch("alice", cmds, "batch"));
  EXPECT_CODE(st, kNotFound);
  EXPECT_EQ(st.nodes(), std::vector<NodeId>{N(77)});
  EXPECT_EQ(doc.revision(), 0u);
  EXPECT_TRUE(doc.skeleton() == original);
  EXPECT_EQ(doc.History("alice"), nullptr);
  EXPECT_EQ(doc.ChangeRecordCount(), 0u);
  std::vector<BatchCommand> one = {AddLeaf(N(77))};
  EXPECT_CODE(doc.CommitBatch("alice", one, "add-node"), kNotFound);
  std::vector<BatchCommand> stale = {Stale()};
  EXPECT_CODE(doc.CommitBatch("alice", stale, "unlink"), kFailedPrecondition);
  EXPECT_EQ(doc.revision(), 0u);
}

TEST(BatchTest, ValidateOnlyReturnsTheEditWithoutCommitting) {
  Document doc(MakeChain(4));
  const Skeleton original = doc.skeleton();
  std::vector<BatchCommand> one = {AddLeaf(N(3))};
  StatusOr<BatchCommit> dry = doc.CommitBatch("alice", one, "add-node", "", true);
  ASSERT_OK(dry);
  EXPECT_FALSE(dry->committed);
  EXPECT_EQ(dry->revision, 0u);
  EXPECT_EQ(dry->edit.added_nodes.size(), 1u);
  EXPECT_TRUE(doc.skeleton() == original);
  EXPECT_EQ(doc.skeleton().next_id(), N(4));  // one command: nothing applied, no id used
  // The real run then produces exactly the edit the dry run announced.
  StatusOr<BatchCommit> real = doc.CommitBatch("alice", one, "add-node");
  ASSERT_OK(real);
  EXPECT_EQ(real->edit, dry->edit);

  std::vector<BatchCommand> two = {AddLeaf(N(0)), MoveNewest(Vec3(0, 1, 0))};
  const Skeleton before = doc.skeleton();
  dry = doc.CommitBatch("alice", two, "batch", "", true);
  ASSERT_OK(dry);
  EXPECT_TRUE(doc.skeleton() == before);
  EXPECT_EQ(doc.revision(), 1u);
  EXPECT_EQ(doc.History("alice")->undo.size(), 1u);
}

TEST(BatchTest, BatchesMergeByKeyLikeSingleCommits) {
  Document doc(MakeChain(4));
  std::vector<BatchCommand> cmds = {MoveNewest(Vec3(0, 1, 0)), MoveNewest(Vec3(0, 1, 0))};
  ASSERT_OK(doc.CommitBatch("alice", cmds, "move", "drag"));
  ASSERT_OK(doc.CommitBatch("alice", cmds, "move", "drag"));
  EXPECT_EQ(doc.revision(), 2u);
  ASSERT_EQ(doc.History("alice")->undo.size(), 1u);
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_TRUE(doc.skeleton() == MakeChain(4));
}

TEST(BatchTest, ACommandPastTheIdLimitIsRefusedNotWrapped) {
  Document doc(MakeChain(4));
  Skeleton near_top = MakeChain(4);
  near_top.ReserveIdsBelow(NodeId{~std::uint64_t{0}});
  Document full(std::move(near_top));
  for (Document* d : {&doc, &full}) {
    std::vector<BatchCommand> two = {AddLeaf(N(3)), AddLeaf(N(0))};
    StatusOr<BatchCommit> c = d->CommitBatch("alice", two, "batch");
    if (d == &doc) {
      ASSERT_OK(c);
      continue;
    }
    EXPECT_CODE(c, kResourceExhausted);
    EXPECT_EQ(c.status().reason(), "IDS_EXHAUSTED");
    EXPECT_EQ(d->revision(), 0u);
    EXPECT_TRUE(d->skeleton() == MakeChain(4));
    std::vector<BatchCommand> one = {AddLeaf(N(3))};
    EXPECT_EQ(d->CommitBatch("alice", one, "add").status().reason(), "IDS_EXHAUSTED");
    EXPECT_TRUE(d->skeleton() == MakeChain(4));
  }
}

}  // namespace
}  // namespace skeletonlab
