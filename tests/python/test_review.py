"""Reviewing as a team through the Python package against a real server:
review marks per user (doc.review, doc.clear_review), coverage and stale
marks (doc.review_status) computed by hand after edits by other users, the
next unreviewed branch for one user and for the team, review events in the
feed, marks and comment threads across a restart, comment threads (replies,
who resolved them, orphaned anchors) and the refusals.

Every test works on the star (conftest.star_nodes): branching node 0 at the
origin, arms 1-2-3 (+x), 4-5-6 (+y), 7-8-9 (+z), radii 0.1; 10 nodes. Its
branches, by their canonical reference (the first link, from the branching
end): (0, 1) holding 0, 1, 2, 3; (0, 4) holding 0, 4, 5, 6; (0, 7) holding
0, 7, 8, 9. The branching node 0 belongs to all three.
"""

import dataclasses
import queue
import threading
import time

import pytest

import skeletonlab
from conftest import close_to, start_server, star_nodes, stop_server
from skeletonlab._proto.v1 import collaboration_pb2


@pytest.fixture
def team(connect_as):
    """One star document opened by alice (who creates it), bob and carol."""
    nodes, links = star_nodes()
    alice = connect_as("alice").create("review star", nodes=nodes, links=links)
    docs = {"alice": alice}
    for user in ("bob", "carol"):
        docs[user] = connect_as(user).open(alice.id)
    return docs


def stale_of(status):
    """The stale marks as plain tuples (user, nodes, changed_by, revision)."""
    return [(s.user, s.nodes, s.changed_by, s.revision) for s in status.stale]


class Events:
    """A feed read on a thread, so that a missing event fails the test after
    a timeout instead of blocking it."""

    def __init__(self, doc):
        self._feed = doc.watch(include_skeleton=False)
        self._queue = queue.Queue()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        assert self.next("snapshot").kind == "snapshot"

    def _run(self):
        try:
            for event in self._feed:
                self._queue.put(event)
        except Exception as e:  # handed to the test
            self._queue.put(e)

    def next(self, kind, timeout=15.0):
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            assert left > 0, f"no {kind} event within {timeout} s"
            try:
                event = self._queue.get(timeout=left)
            except queue.Empty:
                continue
            if isinstance(event, Exception):
                raise event
            if event.kind == kind:
                return event

    def close(self):
        self._feed.close()
        self._thread.join(10)


# ------------------------------------------------------------------ two reviewers

def test_two_reviewers_with_edits_by_a_third(team):
    alice, bob, carol = team["alice"], team["bob"], team["carol"]
    assert alice.revision == 0

    s = alice.review(branch=(0, 1))
    assert isinstance(s, skeletonlab.ReviewStatus)
    assert s.changed == [0, 1, 2, 3] and s.revision == 0 and s.document == alice.id
    # bob names the arm 0-4-5-6 by its two ends.
    s = bob.review(branch="6-0")
    assert s.changed == [0, 4, 5, 6]
    # 10 nodes; alice 0-3 and bob 0, 4-6: 4 each; anyone: 0-6, 7 nodes.
    s = carol.review_status()
    assert (s.nodes, s.revision, s.changed) == (10, 0, [])
    assert s.coverage == {"alice": 0.4, "bob": 0.4}
    assert (s.any_nodes, s.any) == (7, 0.7) and s.stale == []
    assert s.users == [skeletonlab.ReviewCoverage("alice", 4, 0.4, 0),
                       skeletonlab.ReviewCoverage("bob", 4, 0.4, 0)]
    assert s.user("carol") is None and s.user("bob").fresh == 4
    # Marking again at the same revision changes nothing.
    assert alice.review(nodes=[3, 2]).changed == []

    # carol moves 2 (revision 1): alice's mark on 2 goes stale. alice keeps
    # 0, 1, 3 (3 of 10); anyone: 0, 1, 3, 4, 5, 6 (6 of 10).
    carol.move(nodes=[2], translation=(0, 0.5, 0))
    s = alice.review_status()
    assert s.revision == 1
    assert s.coverage == {"alice": 0.3, "bob": 0.4}
    assert (s.any_nodes, s.any) == (6, 0.6)
    assert stale_of(s) == [("alice", [2], "carol", 1)]
    assert s.user("alice") == skeletonlab.ReviewCoverage("alice", 3, 0.3, 1)

    # Locking 5 (revision 2) and setting the articulation flag on 4
    # (revision 3) change nothing a reviewer looked at: bob's marks stay.
    carol.lock([5])
    carol.articulation(nodes=[4], on=True)
    s = bob.review_status()
    assert s.revision == 3
    assert s.coverage == {"alice": 0.3, "bob": 0.4} and len(s.stale) == 1

    # A tag on 6 (revision 4) does: bob keeps 0, 4, 5 (3 of 10); anyone:
    # 0, 1, 3, 4, 5 (5 of 10).
    carol.tag([6], "ends")
    s = bob.review_status()
    assert s.coverage == {"alice": 0.3, "bob": 0.3} and (s.any_nodes, s.any) == (5, 0.5)
    assert stale_of(s) == [("alice", [2], "carol", 1), ("bob", [6], "carol", 4)]

    # carol removes the leaf 3 (revision 5): 9 nodes left. alice's mark on 3
    # goes stale with it; her mark on 2 (which loses the link 2-3) stays
    # stale from revision 1, the first change after her review.
    # alice: 0, 1 fresh, 2/9; bob: 0, 4, 5, 3/9; anyone: 0, 1, 4, 5, 4/9.
    carol.remove(nodes=[3])
    s = alice.review_status()
    assert (s.nodes, s.revision) == (9, 5)
    assert s.coverage == pytest.approx({"alice": 2 / 9, "bob": 3 / 9})
    assert s.any_nodes == 4 and s.any == pytest.approx(4 / 9)
    assert stale_of(s) == [("alice", [2], "carol", 1), ("alice", [3], "carol", 5),
                           ("bob", [6], "carol", 4)]
    assert [(u.user, u.fresh, u.stale) for u in s.users] == [("alice", 2, 2), ("bob", 3, 1)]

    # alice reviews her arm again (now 0, 1, 2): every mark of it is renewed
    # at revision 5, the stale 2 as well as 0 and 1 (made at revision 0).
    # alice: 0, 1, 2, 3/9; anyone: 0, 1, 2, 4, 5, 5/9.
    s = alice.review(branch=(1, 2))
    assert s.changed == [0, 1, 2] and s.revision == 5
    assert s.coverage == pytest.approx({"alice": 3 / 9, "bob": 3 / 9})
    assert s.any_nodes == 5
    assert stale_of(s) == [("alice", [3], "carol", 5), ("bob", [6], "carol", 4)]
    # The stale mark on the removed 3 goes only by clearing it by its id.
    s = alice.clear_review(nodes=[3])
    assert s.changed == [3]
    assert stale_of(s) == [("bob", [6], "carol", 4)]
    assert s.user("alice") == skeletonlab.ReviewCoverage("alice", 3, pytest.approx(3 / 9), 0)
    # Marks made no revision: the history holds carol's five edits only.
    assert alice.info().revision == 5
    assert [(r.revision, r.author) for r in alice.history() if r.revision > 0] == [
        (5, "carol"), (4, "carol"), (3, "carol"), (2, "carol"), (1, "carol")]


# ------------------------------------------------------------------ three reviewers

def test_three_reviewers_and_the_next_branch(team):
    alice, bob, carol = team["alice"], team["bob"], team["carol"]
    assert alice.review(all=True).changed == list(range(10))
    bob.review(branch=(0, 4))
    carol.review(nodes=[9, 8, 7, 8])
    s = alice.review_status()
    # alice 10/10, bob 0, 4, 5, 6 = 4/10, carol 7, 8, 9 = 3/10; anyone 10/10.
    assert s.coverage == {"alice": 1.0, "bob": 0.4, "carol": 0.3}
    assert (s.any_nodes, s.any) == (10, 1.0)
    assert alice.next_unreviewed() is None and alice.next_unreviewed(team=True) is None

    # bob splits the link 8-9 with a midpoint, node 10 (revision 1): 8 and 9
    # change their links, so alice's and carol's marks on them go stale; 10
    # has no mark. 11 nodes: alice 0-7, 8/11; bob 4/11; carol 7, 1/11;
    # anyone 0-7, 8/11.
    r = bob.midpoint(8, 9)
    assert r.added == [10] and r.revision == 1
    s = carol.review_status()
    assert s.nodes == 11
    assert s.coverage == pytest.approx({"alice": 8 / 11, "bob": 4 / 11, "carol": 1 / 11})
    assert s.any_nodes == 8
    assert stale_of(s) == [("alice", [8, 9], "bob", 1), ("carol", [8, 9], "bob", 1)]

    # carol resizes 5 (revision 2): alice's and bob's marks on 5 go stale.
    # Then carol moves 7 (revision 3), which she reviewed herself: her own
    # mark goes stale, changed by her, and alice's too.
    # alice: 0, 1, 2, 3, 4, 6 = 6/11; bob: 0, 4, 6 = 3/11; carol: none, 0;
    # anyone: 0, 1, 2, 3, 4, 6 = 6/11.
    carol.set_radius(nodes=[5], value=0.3)
    carol.move(nodes=[7], translation=(0.5, 0, 0))
    s = bob.review_status()
    assert s.revision == 3
    assert s.coverage == pytest.approx({"alice": 6 / 11, "bob": 3 / 11, "carol": 0.0})
    assert s.any_nodes == 6 and s.any == pytest.approx(6 / 11)
    # alice's stale marks: 5, 7, 8, 9; bob's: 5; carol's: 7, 8, 9.
    assert [(u.user, u.fresh, u.stale) for u in s.users] == [
        ("alice", 6, 4), ("bob", 3, 1), ("carol", 0, 3)]
    assert stale_of(s) == [
        ("alice", [8, 9], "bob", 1), ("alice", [5], "carol", 2), ("alice", [7], "carol", 3),
        ("bob", [5], "carol", 2),
        ("carol", [8, 9], "bob", 1), ("carol", [7], "carol", 3)]

    # The next branch in the order (0, 1) < (0, 4) < (0, 7) (the arm 0-7 is
    # now 0, 7, 8, 10, 9):
    # carol has no fresh mark: (0, 1) with all of it, 3 branches left;
    n = carol.next_unreviewed()
    assert isinstance(n, skeletonlab.NextUnreviewed)
    assert (n.branch, n.nodes, n.remaining) == ((0, 1), [0, 1, 2, 3], 3)
    # bob has 0, 4, 6: (0, 1) without 0;
    n = bob.next_unreviewed()
    assert (n.branch, n.nodes, n.remaining) == ((0, 1), [1, 2, 3], 3)
    # alice has the arm (0, 1) whole, and (0, 4) but 5;
    n = alice.next_unreviewed()
    assert (n.branch, n.nodes, n.remaining) == ((0, 4), [5], 2)
    # the team (anyone's fresh marks: 0-4, 6) is where alice is; the arm
    # (0, 7) lacks 7, 8, 10, 9, in branch order.
    n = carol.next_unreviewed(team=True)
    assert (n.branch, n.nodes, n.remaining) == ((0, 4), [5], 2)

    # alice reviews the branch she is given, carol the arm 0-7 by its ends.
    assert alice.review(branch=alice.next_unreviewed().branch).changed == [0, 4, 5, 6]
    assert carol.review(branch="0-9").changed == [0, 7, 8, 9, 10]
    assert carol.next_unreviewed(team=True) is None
    n = alice.next_unreviewed()
    assert (n.branch, n.nodes, n.remaining) == ((0, 7), [7, 8, 10, 9], 1)
    n = bob.next_unreviewed(team=False)
    assert (n.branch, n.nodes, n.remaining) == ((0, 1), [1, 2, 3], 3)
    s = bob.review_status()
    # alice: 0-6 = 7/11; bob 3/11; carol 0, 7, 8, 9, 10 = 5/11; anyone 11/11.
    assert s.coverage == pytest.approx({"alice": 7 / 11, "bob": 3 / 11, "carol": 5 / 11})
    assert (s.any_nodes, s.any) == (11, 1.0)
    # alice's 7, 8, 9 stay stale (she reviewed the arm (0, 4) only), and so
    # does bob's 5.
    assert stale_of(s) == [("alice", [8, 9], "bob", 1), ("alice", [7], "carol", 3),
                           ("bob", [5], "carol", 2)]

    # Clearing: bob clears all of his marks and is no longer listed.
    s = bob.clear_review(all=True)
    assert s.changed == [0, 4, 5, 6] and list(s.coverage) == ["alice", "carol"]
    assert bob.clear_review(all=True).changed == []
    # The whole arm cleared by one of its links; no revision made by any of it.
    assert carol.clear_review(branch=(8, 10)).changed == [0, 7, 8, 9, 10]
    assert alice.info().revision == 3
    assert [r.revision for r in alice.history() if r.revision > 0] == [3, 2, 1]


def test_marking_makes_no_revision(team):
    alice, bob = team["alice"], team["bob"]
    alice.move(nodes=[1], translation=(0, 0, 0.5))
    history = alice.history()
    s = bob.review(all=True)
    assert s.revision == 1 and s.changed == list(range(10))
    bob.clear_review(nodes=[1, 2])
    bob.review(nodes=[2])
    # The revision, the history, the replicas and bob's undo are as before.
    assert alice.info().revision == 1 and bob.info().revision == 1
    assert [r.revision for r in alice.history()] == [r.revision for r in history]
    assert alice.sync() == 1 and bob.sync() == 1
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        bob.undo()
    assert info.value.reason == "NOTHING_TO_UNDO"
    # An editor's expected_revision still holds after a review.
    r = alice.set_radius(nodes=[3], value=0.2, expected_revision=1)
    assert r.revision == 2
    # A review is made at the revision current when it is made.
    assert bob.review(nodes=[3]).revision == 2


# ------------------------------------------------------------------ events

def test_review_events_in_the_feed(team):
    alice, bob = team["alice"], team["bob"]
    events = Events(bob)
    try:
        alice.move(nodes=[9], translation=(0, 0, 1))
        assert events.next("change").revision == 1
        before = int(time.time() * 1000)
        alice.review(nodes=[2, 1])
        e = events.next("review")
        assert isinstance(e, skeletonlab.ReviewEvent)
        assert (e.action, e.user, e.nodes, e.revision) == ("marked", "alice", [1, 2], 1)
        assert before - 1000 <= e.time_ms <= int(time.time() * 1000) + 1000
        assert e.time.year >= 2024
        # A call that changes no mark sends nothing (alice's mark on 1 is
        # fresh at this revision already; bob has no mark to clear), so the
        # next review event is alice's clearing of node 2.
        alice.review(nodes=[1])
        bob.clear_review(nodes=[1])
        alice.clear_review(nodes=[2])
        e = events.next("review")
        assert (e.action, e.user, e.nodes) == ("cleared", "alice", [2])
        # Comment events carry the thread.
        c = alice.comment("is 9 right?", node=9)
        bob.comment("it moved", reply_to=c)
        added = [events.next("comment"), events.next("comment")]
        assert [(x.action, x.user, x.comment.reply_to) for x in added] == [
            ("added", "alice", None), ("added", "bob", c.id)]
    finally:
        events.close()


# ------------------------------------------------------------------ comments

def test_comment_replies_resolver_and_orphans(team):
    alice, bob, carol = team["alice"], team["bob"], team["carol"]
    c = alice.comment("is the tip 3 real?", node=3)
    assert (c.reply_to, c.resolved_by, c.resolved_time_ms, c.orphaned) == (None, None, 0, False)
    assert c.resolved_time is None and not c.is_reply

    r1 = bob.comment("looks spurious", reply_to=c)
    assert r1.reply_to == c.id and r1.is_reply
    # A reply takes the thread's anchor: the node 3 and its position.
    assert r1.node == 3 and r1.branch is None and close_to(r1.position, (3, 0, 0))
    # A reply to a reply joins the same thread (reply_to is its first comment).
    r2 = carol.comment("agreed", reply_to=r1.id)
    assert r2.reply_to == c.id and r2.node == 3

    # A branch comment's replies take the branch.
    b = carol.comment("too straight", branch="4-5")
    rb = alice.comment("will smooth it", reply_to=b.id)
    assert rb.branch == b.branch and rb.node is None

    # Filtered by author; replies are listed like any comment.
    assert [x.id for x in alice.comments(author="bob")] == [r1.id]
    assert [x.id for x in alice.comments(author="carol")] == [r2.id, b.id]
    assert alice.comments(author="nobody") == []
    assert [x.id for x in bob.comments()] == [c.id, r1.id, r2.id, b.id, rb.id]

    # bob resolves alice's comment: who and when.
    before = int(time.time() * 1000)
    resolved = bob.resolve_comment(c)
    after = int(time.time() * 1000)
    assert resolved.resolved and resolved.resolved_by == "bob"
    assert before - 1000 <= resolved.resolved_time_ms <= after + 1000
    assert resolved.resolved_time.timestamp() == pytest.approx(resolved.resolved_time_ms / 1000)
    assert c.id not in [x.id for x in alice.comments()]
    (listed,) = [x for x in alice.comments(include_resolved=True, author="alice")
                 if x.id == c.id]
    assert listed.resolved_by == "bob"
    # Reopening clears both.
    reopened = alice.resolve_comment(c.id, resolved=False)
    assert (reopened.resolved, reopened.resolved_by, reopened.resolved_time_ms) == (False, None, 0)
    assert reopened.resolved_time is None

    # carol removes the node 3: the thread is orphaned and keeps its node id
    # and last position; a new reply joins it orphaned too.
    carol.remove(nodes=[3])
    thread = {x.id: x for x in alice.comments() if x.node == 3}
    assert set(thread) == {c.id, r1.id, r2.id}
    for x in thread.values():
        assert x.orphaned and x.node == 3 and close_to(x.position, (3, 0, 0))
    late = alice.comment("gone now", reply_to=c)
    assert late.orphaned and late.node == 3
    assert not [x for x in alice.comments() if x.id == b.id][0].orphaned

    # carol's undo brings the node back: the thread is anchored again.
    carol.undo()
    alice.sync()
    assert 3 in alice.nodes
    for x in alice.comments():
        if x.node == 3:
            assert not x.orphaned, x

    # A thread's first comment is not deleted from under its replies.
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        alice.delete_comment(c)
    assert info.value.reason == "HAS_REPLIES"
    for reply, author in ((r1, bob), (r2, carol), (late, alice)):
        author.delete_comment(reply)
    alice.delete_comment(c)
    assert c.id not in [x.id for x in alice.comments(include_resolved=True)]


def test_comment_refusals(team):
    alice, bob = team["alice"], team["bob"]
    c = alice.comment("a note", node=2)
    # A reply takes its thread's anchor: one giving an anchor is refused.
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        bob.comment("here instead", node=5, reply_to=c)
    assert info.value.reason == "ANCHORED_REPLY"
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        bob.comment("here instead", branch=(4, 5), reply_to=c.id)
    assert info.value.reason == "ANCHORED_REPLY"
    with pytest.raises(skeletonlab.NotFound) as info:
        bob.comment("to nothing", reply_to="c999")
    assert info.value.reason == "UNKNOWN_COMMENT"
    # Malformed before sending.
    for bad in ("", 12, ("c1",)):
        with pytest.raises(skeletonlab.InvalidArgument) as info:
            bob.comment("x", reply_to=bad)
        assert info.value.reason == "BAD_PARAMETER"
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        bob.comments(author="")
    assert info.value.reason == "BAD_PARAMETER"
    assert [x.id for x in alice.comments()] == [c.id]


# ------------------------------------------------------------------ refusals

def test_review_refusals_change_nothing(team):
    alice = team["alice"]
    # Exactly one target, checked before sending.
    for kwargs in ({}, {"nodes": []}, {"nodes": [1], "all": True},
                   {"nodes": [1], "branch": (0, 1)}, {"branch": (0, 1), "all": True},
                   {"all": 1}, {"nodes": ["1"]}, {"branch": "1-"}):
        for call in (alice.review, alice.clear_review):
            with pytest.raises(skeletonlab.InvalidArgument) as info:
                call(**kwargs)
            assert info.value.reason == "BAD_PARAMETER", (call, kwargs)
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        alice.next_unreviewed(team="yes")
    assert info.value.reason == "BAD_PARAMETER"

    # The server's own refusals of a request without or with several targets.
    collaboration = alice._client._collaboration
    for req, reason in (
            (collaboration_pb2.ReviewRequest(document=alice.id), "NO_TARGET"),
            (collaboration_pb2.ReviewRequest(document=alice.id, nodes=[1], all=True),
             "SEVERAL_TARGETS")):
        for method in (collaboration.MarkReviewed, collaboration.ClearReview):
            with pytest.raises(skeletonlab.InvalidArgument) as info:
                alice._client._call(method, req)
            assert info.value.reason == reason

    # Unknown nodes, named; nothing is marked, not even the known node 1.
    with pytest.raises(skeletonlab.NotFound) as info:
        alice.review(nodes=[1, 99, 77])
    assert isinstance(info.value, LookupError)
    assert info.value.reason == "UNKNOWN_NODE" and info.value.nodes == [77, 99]
    # 1 and 5 are neither linked nor the ends of one branch.
    with pytest.raises(skeletonlab.NotFound) as info:
        alice.review(branch=(1, 5))
    assert info.value.reason == "UNKNOWN_BRANCH"
    with pytest.raises(skeletonlab.NotFound):
        alice.review(branch=(1, 99))
    # Clearing takes the ids of nodes that are gone: nothing to clear here.
    assert alice.clear_review(nodes=[99]).changed == []
    s = alice.review_status()
    assert s.users == [] and s.any_nodes == 0 and s.coverage == {}
    assert alice.info().revision == 0
    # An unknown document.
    other = skeletonlab.Document(alice._client, dataclasses.replace(alice._info, id="nosuchdoc"))
    with pytest.raises(skeletonlab.NotFound):
        other.review_status()


def test_an_empty_document_has_zero_coverage(connect_as):
    doc = connect_as("alice").create("empty")
    s = doc.review_status()
    assert (s.nodes, s.any_nodes, s.any, s.users, s.stale) == (0, 0, 0.0, [], [])
    assert doc.next_unreviewed() is None and doc.next_unreviewed(team=True) is None
    assert doc.review(all=True).changed == []


def test_an_isolated_node_comes_after_the_branches(connect_as):
    nodes, links = star_nodes(arms=1, length=2)  # 0-1-2, one branch (0, 1)
    nodes.append((5, (9.0, 9.0, 9.0), 0.1))
    doc = connect_as("alice").create("with an isolated node", nodes=nodes, links=links)
    doc.review(branch=(1, 2))
    n = doc.next_unreviewed()
    assert (n.branch, n.nodes, n.remaining) == (None, [5], 1)
    assert doc.review(nodes=[5]).coverage == {"alice": 1.0}
    assert doc.next_unreviewed() is None


# ------------------------------------------------------------------ restart

def test_marks_staleness_and_threads_survive_a_restart():
    srv = start_server()
    try:
        nodes, links = star_nodes()
        with skeletonlab.connect(srv.address, user="alice") as a, \
                skeletonlab.connect(srv.address, user="bob") as b:
            alice = a.create("restart", nodes=nodes, links=links, live=False)
            bob = b.open(alice.id, live=False)
            alice.review(all=True)
            bob.review(branch=(0, 7))
            bob.move(nodes=[3], translation=(1, 0, 0))  # revision 1
            c = alice.comment("check 6", node=6)
            bob.comment("checked", reply_to=c)
            bob.resolve_comment(c)
            bob.remove(nodes=[6])  # revision 2: the thread is orphaned
            before = alice.review_status()
            # 9 nodes (6 is gone). alice reviewed all 10: 3 went stale at
            # revision 1 (moved), 6 (removed) and 5 (its link to 6 went) at
            # revision 2; fresh: 0, 1, 2, 4, 7, 8, 9 = 7/9. bob: 0, 7, 8, 9 =
            # 4/9. Anyone: alice's 7 (bob's are among them) = 7/9.
            assert (before.nodes, before.any_nodes) == (9, 7)
            assert before.coverage == pytest.approx({"alice": 7 / 9, "bob": 4 / 9})
            assert stale_of(before) == [("alice", [3], "bob", 1), ("alice", [5, 6], "bob", 2)]
            threads_before = alice.comments(include_resolved=True)
        srv.restart()
        with skeletonlab.connect(srv.address, user="alice") as a, \
                skeletonlab.connect(srv.address, user="bob") as b:
            alice = a.open(before.document, live=False)
            bob = b.open(before.document, live=False)
            assert alice.review_status() == before
            after = alice.comments(include_resolved=True)
            assert after == threads_before
            (first,) = [x for x in after if x.reply_to is None]
            (reply,) = [x for x in after if x.reply_to is not None]
            assert (first.resolved_by, first.orphaned, reply.reply_to, reply.orphaned) == (
                "bob", True, first.id, True)
            # Staleness goes on after the restart: bob moves 8 (revision 3),
            # which alice and bob reviewed.
            bob.move(nodes=[8], translation=(0, 0, 1))
            s = bob.review_status()
            assert stale_of(s) == [("alice", [3], "bob", 1), ("alice", [5, 6], "bob", 2),
                                   ("alice", [8], "bob", 3), ("bob", [8], "bob", 3)]
            assert s.coverage == pytest.approx({"alice": 6 / 9, "bob": 3 / 9})
            n = bob.next_unreviewed()
            assert (n.branch, n.nodes, n.remaining) == ((0, 1), [1, 2, 3], 3)
            n = bob.next_unreviewed(team=True)
            assert (n.branch, n.nodes, n.remaining) == ((0, 1), [3], 3)
            # bob's undo of the move of 8 then of the removal anchors the
            # thread again.
            bob.undo()
            bob.undo()
            assert 6 in bob.skeleton().nodes
            assert not any(x.orphaned for x in alice.comments(include_resolved=True))
    finally:
        stop_server(srv)


def test_history_lists_annotations_and_old_revisions_read_them(team):
    alice, bob = team["alice"], team["bob"]
    r0 = alice.revision
    c = alice.comment("arm end", node=3)
    bob.review(branch=(0, 1))
    alice.move(nodes=[3], translation=(0, 0, 1))
    bob.resolve_comment(c)
    # Without annotations, the history is the revisions only.
    assert all(not r.is_annotation for r in alice.history())
    log = alice.history(limit=4, annotations=True)
    assert [(r.revision, r.kind, r.op, r.author) for r in log] == [
        (r0 + 1, "comment", "resolve", "bob"),
        (r0 + 1, "edit", "move", "alice"),
        (r0, "review", "review", "bob"),
        (r0, "comment", "comment", "alice")]
    assert log[0].comment == c.id and log[2].nodes == 4 and log[1].nodes is None
    # As they were at r0: the comment open, bob's marks all fresh.
    (then,) = alice.comments(include_resolved=True, revision=r0)
    assert not then.resolved and then.resolved_by is None
    (now,) = alice.comments(include_resolved=True)
    assert now.resolved and now.resolved_by == "bob"
    s = alice.review_status(revision=r0, include_marks=True)
    assert s.revision == r0 and s.coverage == {"bob": 0.4}
    assert s.marks == {"bob": [0, 1, 2, 3]} and stale_of(s) == []
    s = alice.review_status(include_marks=True)
    assert s.marks == {"bob": [0, 1, 2]}
    assert stale_of(s) == [("bob", [3], "alice", r0 + 1)]
    with pytest.raises(skeletonlab.NotFound):
        alice.comments(revision=r0 + 5)


def test_history_pages_of_any_size_list_the_same_entries(team):
    """The merged listing of revisions and annotations, read in pages of 1, 2
    and 3 entries, gives exactly the entries of one large page, in order."""
    from skeletonlab._proto.v1 import history_pb2
    alice, bob = team["alice"], team["bob"]
    for i in range(3):
        c = alice.comment("note %d" % i, node=3)
        bob.review(nodes=[i])
        alice.move(nodes=[i + 1], translation=(0, 0, 0.1))
        bob.resolve_comment(c)
    bob.review(nodes=[9])  # annotations after the last revision too
    stub = alice._client._history

    def listing(size):
        out, token = [], ""
        while True:
            resp = alice._client._call(stub.ListRevisions, history_pb2.ListRevisionsRequest(
                document=alice.id, page_size=size, page_token=token, include_annotations=True))
            assert len(resp.revisions) <= size
            out += [(r.revision, r.kind, r.op, r.comment, r.time_ms) for r in resp.revisions]
            token = resp.next_page_token
            if not token:
                return out

    everything = listing(1000)
    # 4 revisions (creation and 3 moves) and 3 x 3 + 1 annotations.
    assert len(everything) == 4 + 10
    assert [e[1] for e in everything[:2]] == ["review", "comment"]
    for size in (1, 2, 3):
        assert listing(size) == everything, size
