// ReplicaState fed with hand-made watch events: snapshots, ordered changes,
// duplicates, gaps, deltas that do not fit, comments, presence, heartbeats.
#include "client/cpp/replica_state.h"

#include <gtest/gtest.h>

namespace skeletonlab::client {
namespace {

v1::Node MakeNode(std::uint64_t id, double x, double r = 0.1) {
  v1::Node n;
  n.set_id(id);
  n.mutable_position()->set_x(x);
  n.set_radius(r);
  return n;
}

v1::Link MakeLink(std::uint64_t a, std::uint64_t b) {
  v1::Link l;
  l.set_a(a);
  l.set_b(b);
  return l;
}

// A chain 0-1-2 at revision `revision`.
v1::WatchEvent Snapshot(std::uint64_t revision, bool resync = false) {
  v1::WatchEvent e;
  v1::Snapshot* s = e.mutable_snapshot();
  s->set_reason(resync ? v1::Snapshot::RESYNC : v1::Snapshot::INITIAL);
  s->set_revision(revision);
  s->mutable_document()->set_id("doc");
  s->mutable_document()->set_name("chain");
  for (int i = 0; i < 3; ++i) *s->mutable_skeleton()->add_nodes() = MakeNode(i, i);
  *s->mutable_skeleton()->add_links() = MakeLink(0, 1);
  *s->mutable_skeleton()->add_links() = MakeLink(1, 2);
  s->mutable_skeleton()->set_next_id(3);
  return e;
}

// Adds node `id` linked to `anchor`.
v1::WatchEvent AddLeaf(std::uint64_t revision, std::uint64_t id, std::uint64_t anchor) {
  v1::WatchEvent e;
  v1::Change* c = e.mutable_change();
  c->set_revision(revision);
  c->set_author("alice");
  c->set_op("add-node");
  *c->mutable_delta()->add_added_nodes() = MakeNode(id, 10.0 + id);
  *c->mutable_delta()->add_added_links() = MakeLink(anchor, id);
  c->mutable_delta()->set_next_id(id + 1);
  return e;
}

v1::WatchEvent MoveNode(std::uint64_t revision, std::uint64_t id, double from, double to) {
  v1::WatchEvent e;
  v1::Change* c = e.mutable_change();
  c->set_revision(revision);
  c->set_op("move");
  v1::NodeChange* ch = c->mutable_delta()->add_changed_nodes();
  *ch->mutable_before() = MakeNode(id, from);
  *ch->mutable_after() = MakeNode(id, to);
  return e;
}

using Outcome = ReplicaState::Outcome;

TEST(ReplicaStateTest, SnapshotReplacesTheData) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  EXPECT_EQ(s.ResumeRevision(), 0u);
  ASSERT_EQ(s.Feed(Snapshot(4), &events), Outcome::kApplied);
  const ReplicaData& d = s.data();
  EXPECT_TRUE(d.has_snapshot);
  EXPECT_EQ(d.revision, 4u);
  EXPECT_EQ(d.id, "doc");
  EXPECT_EQ(d.nodes.size(), 3u);
  EXPECT_EQ(d.link_count, 2u);
  EXPECT_EQ(d.next_id, 3u);
  EXPECT_EQ(d.SortedLinks(), (std::vector<LinkPair>{{0, 1}, {1, 2}}));
  EXPECT_EQ(d.adjacency.at(1).size(), 2u);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, ReplicaEvent::Kind::kSnapshot);
  EXPECT_FALSE(events[0].resync);
  EXPECT_EQ(s.ResumeRevision(), 4u);
}

TEST(ReplicaStateTest, AppliesChangesInOrder) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(4), &events);
  events.clear();
  ASSERT_EQ(s.Feed(AddLeaf(5, 3, 2), &events), Outcome::kApplied);
  ASSERT_EQ(s.Feed(MoveNode(6, 0, 0.0, -1.0), &events), Outcome::kApplied);
  const ReplicaData& d = s.data();
  EXPECT_EQ(d.revision, 6u);
  EXPECT_EQ(d.nodes.size(), 4u);
  EXPECT_EQ(d.nodes.at(0).x, -1.0);
  EXPECT_EQ(d.nodes.at(3).x, 13.0);
  EXPECT_EQ(d.next_id, 4u);
  EXPECT_EQ(d.SortedLinks(), (std::vector<LinkPair>{{0, 1}, {1, 2}, {2, 3}}));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, ReplicaEvent::Kind::kChange);
  EXPECT_EQ(events[0].revision, 5u);
  EXPECT_EQ(events[0].author, "alice");
  ASSERT_EQ(events[0].added_nodes.size(), 1u);
  EXPECT_EQ(events[0].added_nodes[0].first, 3u);
  EXPECT_EQ(events[0].added_links, (std::vector<LinkPair>{{2, 3}}));
  ASSERT_EQ(events[1].changed_nodes.size(), 1u);
  EXPECT_EQ(events[1].changed_nodes[0].second.x, -1.0);
}

TEST(ReplicaStateTest, RemovalOrderLinksThenNodes) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(1), &events);
  v1::WatchEvent e;
  v1::Change* c = e.mutable_change();
  c->set_revision(2);
  *c->mutable_delta()->add_removed_links() = MakeLink(1, 2);
  *c->mutable_delta()->add_removed_nodes() = MakeNode(2, 2);
  ASSERT_EQ(s.Feed(e, &events), Outcome::kApplied);
  EXPECT_EQ(s.data().nodes.count(2), 0u);
  EXPECT_EQ(s.data().adjacency.count(2), 0u);
  EXPECT_EQ(s.data().adjacency.at(1), (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(s.data().link_count, 1u);
}

TEST(ReplicaStateTest, IgnoresChangesAlreadyContained) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(5), &events);
  events.clear();
  EXPECT_EQ(s.Feed(AddLeaf(5, 3, 2), &events), Outcome::kIgnored);
  EXPECT_EQ(s.Feed(AddLeaf(3, 3, 2), &events), Outcome::kIgnored);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(s.data().nodes.size(), 3u);
}

TEST(ReplicaStateTest, DetectsAGapAndDoesNotApplyIt) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(5), &events);
  ASSERT_EQ(s.Feed(AddLeaf(6, 3, 2), &events), Outcome::kApplied);
  events.clear();
  EXPECT_EQ(s.Feed(AddLeaf(8, 4, 3), &events), Outcome::kGap);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(s.data().revision, 6u);
  EXPECT_EQ(s.data().nodes.count(4), 0u);
  EXPECT_EQ(s.ResumeRevision(), 6u);  // resubscribe from here
  // The missed change, then the one after it, apply normally.
  EXPECT_EQ(s.Feed(AddLeaf(7, 4, 3), &events), Outcome::kApplied);
  EXPECT_EQ(s.Feed(MoveNode(8, 4, 14.0, 0.5), &events), Outcome::kApplied);
  EXPECT_EQ(s.data().nodes.at(4).x, 0.5);
}

TEST(ReplicaStateTest, ChangeBeforeAnySnapshotIsInconsistent) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  EXPECT_EQ(s.Feed(AddLeaf(1, 3, 2), &events), Outcome::kInconsistent);
  EXPECT_FALSE(s.data().has_snapshot);
}

TEST(ReplicaStateTest, DeltaThatDoesNotFitAsksForASnapshot) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(5), &events);
  // Node 1 exists already.
  EXPECT_EQ(s.Feed(AddLeaf(6, 1, 0), &events), Outcome::kInconsistent);
  EXPECT_FALSE(s.data().has_snapshot);
  EXPECT_EQ(s.ResumeRevision(), 0u);
  // A resync snapshot makes it whole again.
  events.clear();
  ASSERT_EQ(s.Feed(Snapshot(9, true), &events), Outcome::kApplied);
  EXPECT_TRUE(events.at(0).resync);
  EXPECT_EQ(s.data().revision, 9u);
  EXPECT_EQ(s.data().nodes.size(), 3u);
}

TEST(ReplicaStateTest, RemovingAStillLinkedNodeIsInconsistent) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(1), &events);
  v1::WatchEvent e;
  e.mutable_change()->set_revision(2);
  *e.mutable_change()->mutable_delta()->add_removed_nodes() = MakeNode(1, 1);
  EXPECT_EQ(s.Feed(e, &events), Outcome::kInconsistent);
}

TEST(ReplicaStateTest, TwoHeartbeatsAheadMeanAGap) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  s.Feed(Snapshot(5), &events);
  v1::WatchEvent hb;
  hb.mutable_heartbeat()->set_revision(6);
  // One can race the change on its way.
  EXPECT_EQ(s.Feed(hb, &events), Outcome::kIgnored);
  EXPECT_EQ(s.Feed(hb, &events), Outcome::kGap);
  // A heartbeat at the replica's revision resets the count.
  s.Feed(AddLeaf(6, 3, 2), &events);
  EXPECT_EQ(s.Feed(hb, &events), Outcome::kIgnored);
  hb.mutable_heartbeat()->set_revision(7);
  EXPECT_EQ(s.Feed(hb, &events), Outcome::kIgnored);
  s.Feed(MoveNode(7, 3, 13.0, 1.0), &events);
  EXPECT_EQ(s.Feed(hb, &events), Outcome::kIgnored);
  EXPECT_EQ(s.Feed(hb, &events), Outcome::kIgnored);
}

TEST(ReplicaStateTest, CommentsAndPresence) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  v1::WatchEvent snap = Snapshot(1);
  v1::Comment* c = snap.mutable_snapshot()->add_comments();
  c->set_id("c1");
  c->set_text("old");
  c->set_node(1);
  s.Feed(snap, &events);
  ASSERT_EQ(s.data().comments.size(), 1u);
  EXPECT_EQ(s.data().comments.at("c1").node, std::optional<std::uint64_t>(1));
  events.clear();

  v1::WatchEvent e;
  e.mutable_comment()->set_kind(v1::CommentEvent::ADDED);
  e.mutable_comment()->set_user("bob");
  v1::Comment* c2 = e.mutable_comment()->mutable_comment();
  c2->set_id("c2");
  c2->set_text("new");
  *c2->mutable_branch() = MakeLink(1, 2);
  ASSERT_EQ(s.Feed(e, &events), Outcome::kApplied);
  EXPECT_EQ(s.data().comments.size(), 2u);
  EXPECT_EQ(s.data().comments.at("c2").branch, std::optional<LinkPair>(LinkPair{1, 2}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, ReplicaEvent::Kind::kComment);
  EXPECT_EQ(events[0].comment_kind, "ADDED");
  EXPECT_EQ(events[0].user, "bob");

  e.mutable_comment()->set_kind(v1::CommentEvent::DELETED);
  s.Feed(e, &events);
  EXPECT_EQ(s.data().comments.count("c2"), 0u);

  v1::WatchEvent p;
  v1::Presence* who = p.mutable_presence()->add_presence();
  who->set_user("carol");
  who->add_selected_nodes(2);
  *who->add_selected_branches() = MakeLink(2, 1);
  who->set_color("#ff0000");
  events.clear();
  s.Feed(p, &events);
  ASSERT_EQ(s.data().presence.size(), 1u);
  EXPECT_EQ(s.data().presence[0].user, "carol");
  EXPECT_EQ(s.data().presence[0].selected_branches, (std::vector<LinkPair>{{1, 2}}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, ReplicaEvent::Kind::kPresence);
}

TEST(ReplicaStateTest, CarriesTypesTagsAndLocks) {
  ReplicaState s;
  std::vector<ReplicaEvent> events;
  v1::WatchEvent snap = Snapshot(1);
  v1::Node* soma = snap.mutable_snapshot()->mutable_skeleton()->mutable_nodes(0);
  soma->set_type(v1::SOMA);
  soma->add_tags("centre");
  soma->set_locked(true);
  snap.mutable_snapshot()->mutable_skeleton()->set_header("source: test\nunits: um");
  ASSERT_EQ(s.Feed(snap, &events), Outcome::kApplied);
  const ReplicaData& d = s.data();
  EXPECT_EQ(d.header, "source: test\nunits: um");
  EXPECT_EQ(d.nodes.at(0).type, 1u);
  EXPECT_EQ(d.nodes.at(0).tags, (std::vector<std::string>{"centre"}));
  EXPECT_TRUE(d.nodes.at(0).locked);
  EXPECT_EQ(d.nodes.at(1).type, 0u);
  EXPECT_TRUE(d.nodes.at(1).tags.empty());
  EXPECT_FALSE(d.nodes.at(1).locked);

  // A set-type and tag of node 2 arrives as a changed node.
  v1::WatchEvent e;
  v1::Change* c = e.mutable_change();
  c->set_revision(2);
  c->set_op("set-type");
  v1::NodeChange* ch = c->mutable_delta()->add_changed_nodes();
  *ch->mutable_before() = MakeNode(2, 2.0);
  *ch->mutable_after() = MakeNode(2, 2.0);
  ch->mutable_after()->set_type(7);
  ch->mutable_after()->add_tags("ends");
  ch->mutable_after()->add_tags("uncertain");
  events.clear();
  ASSERT_EQ(s.Feed(e, &events), Outcome::kApplied);
  EXPECT_EQ(d.nodes.at(2).type, 7u);
  EXPECT_EQ(d.nodes.at(2).tags, (std::vector<std::string>{"ends", "uncertain"}));
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(events[0].changed_nodes.size(), 1u);
  EXPECT_EQ(events[0].changed_nodes[0].second.type, 7u);
  ReplicaNode untagged = d.nodes.at(2);
  untagged.tags.clear();
  EXPECT_NE(untagged, d.nodes.at(2));  // the annotations take part in ==
}

}  // namespace
}  // namespace skeletonlab::client
