"""The replica kept by the change feed: convergence under concurrent edits of
several clients (threads and a separate process), resuming after a server
restart, resync snapshots for a slow watcher, and gap handling."""

import os
import subprocess
import sys
import threading

import grpc
import pytest

import skeletonlab
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab.replica import Replica

import concurrent_editor
from conftest import (chain_nodes, expect_replica_matches_server, start_server, star_nodes,
                      stop_server)


# ------------------------------------------------------------------ convergence

def test_replicas_converge_under_concurrent_edits(server, connect_as):
    nodes, links = star_nodes(arms=4, length=10)
    owner = connect_as("alice").create("busy", nodes=nodes, links=links)
    watcher = connect_as("dave").open(owner.id)  # only watches
    editors = {user: connect_as(user).open(owner.id) for user in ("alice", "bob")}
    outcomes, failures = {}, []

    def edit(user, seed):
        try:
            outcomes[user] = concurrent_editor.edit(editors[user], seed, 60)
        except Exception as e:  # reported below, with the user
            failures.append(f"{user}: {e!r}")

    threads = [threading.Thread(target=edit, args=(u, s))
               for u, s in (("alice", 1), ("bob", 2))]
    script = os.path.join(os.path.dirname(__file__), "concurrent_editor.py")
    process = subprocess.Popen([sys.executable, script, server.address, owner.id, "carol",
                                "3", "60"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        for t in threads:
            t.start()
        done = process.stdout.readline().split()
        for t in threads:
            t.join(300)
        assert not failures, failures
        assert done and done[0] == "done", process.stderr.read()
        out, err = process.communicate("check\n", timeout=120)  # everyone has finished
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 0 and out.strip() == "ok", (out, err)
    committed = sum(c for c, _ in outcomes.values()) + int(done[1])
    assert committed >= 60  # most attempts commit; refusals are legitimate races
    for doc in (watcher, *editors.values()):
        fresh = expect_replica_matches_server(doc)
    assert fresh.revision >= committed
    assert watcher.info().components == 1  # no operation split the skeleton


def test_replica_follows_many_small_edits_in_order(client, connect_as):
    nodes, links = chain_nodes(50)
    doc = client.create("chain", nodes=nodes, links=links)
    other = connect_as("erin").open(doc.id, live=False)
    for i in range(200):
        other.move(nodes=[i % 50], translation=(0, 0, 0.01))
    doc.sync()
    assert doc.revision == 200
    assert doc.nodes[0].position.z == pytest.approx(0.04)
    assert doc.live().gaps == 0
    expect_replica_matches_server(doc)


def test_reads_are_consistent_snapshots(client):
    nodes, links = chain_nodes(10)
    doc = client.create("snap", nodes=nodes, links=links)
    before = doc.nodes
    doc.move(nodes=[0], translation=(0, 0, 1))
    assert before[0].position == (0.0, 0.0, 0.0)  # what a reader holds never changes
    assert doc.nodes[0].position == (0.0, 0.0, 1.0)
    with pytest.raises(TypeError):
        doc.nodes[0] = None


# ------------------------------------------------------------------ reconnecting

def test_replica_resumes_after_server_restart():
    srv = start_server()
    try:
        with skeletonlab.connect(srv.address) as c:
            nodes, links = chain_nodes(20)
            doc = c.create("restart", nodes=nodes, links=links)
            doc.move(nodes=[1], translation=(0, 1, 0))
            replica = doc.live()
            srv.restart()
            with skeletonlab.connect(srv.address, user="frank") as other:
                other_doc = other.open(doc.id, live=False)
                other_doc.move(nodes=[2], translation=(0, 2, 0))
                other_doc.prune(branch=(18, 19))
            doc.sync(timeout=30)
            assert replica.reconnects >= 1
            assert doc.nodes[2].position == (2.0, 2.0, 0.0) and 19 not in doc.nodes
            expect_replica_matches_server(doc)
            # The undo history survived the restart as well.
            doc.undo()
            doc.sync()
            assert doc.nodes[1].position == (1.0, 0.0, 0.0)
    finally:
        stop_server(srv)


def test_slow_replica_gets_a_resync_snapshot():
    srv = start_server(["--watch-queue", "2"])
    try:
        with skeletonlab.connect(srv.address) as c, \
                skeletonlab.connect(srv.address, user="gina") as other:
            nodes, links = chain_nodes(20000)
            doc = c.create("large", nodes=nodes, links=links)
            replica = doc.live()
            other_doc = other.open(doc.id, live=False)
            with replica._cond:  # the feed thread cannot apply anything meanwhile
                for _ in range(15):
                    other_doc.transform_all(translation=(0.0, 0.0, 1.0))
            doc.sync(timeout=60)
            assert replica.resyncs >= 1
            assert doc.nodes[0].position == (0.0, 0.0, 15.0)
            expect_replica_matches_server(doc, timeout=60)
    finally:
        stop_server(srv)


def test_replica_of_unknown_document_reports_not_found(client):
    replica = Replica(client._documents, "no-such-document", client._metadata)
    replica.start()
    try:
        with pytest.raises(skeletonlab.NotFound):
            replica.wait(0, timeout=10)
        with pytest.raises(skeletonlab.NotFound):
            replica.state()
    finally:
        replica.close()
    assert not replica.running


# ------------------------------------------------------------------ gap handling (scripted feed)

class _Error(grpc.RpcError):
    def __init__(self, code):
        self._code = code

    def code(self):
        return self._code

    def details(self):
        return self._code.name

    def trailing_metadata(self):
        return ()


class _FakeCall:
    """A scripted stream: yields its events, raises its error, then waits
    until cancelled (like a live feed)."""

    def __init__(self, script):
        self._script = list(script)
        self._cancelled = threading.Event()

    def __iter__(self):
        for item in self._script:
            if self._cancelled.is_set():
                break
            if isinstance(item, Exception):
                raise item
            yield item
        self._cancelled.wait(30)
        raise _Error(grpc.StatusCode.CANCELLED)

    def cancel(self):
        self._cancelled.set()


class _FakeStub:
    def __init__(self, scripts):
        self.scripts = list(scripts)
        self.requests = []
        self.subscribed = threading.Condition()

    def Watch(self, request, metadata=None):
        with self.subscribed:
            self.requests.append(request.from_revision)
            self.subscribed.notify_all()
            script = self.scripts.pop(0) if self.scripts else []
        return _FakeCall(script)


def _snapshot(revision, node_ids, links):
    e = documents_pb2.WatchEvent()
    s = e.snapshot
    s.reason = documents_pb2.Snapshot.INITIAL
    s.revision = revision
    for i in node_ids:
        n = s.skeleton.nodes.add(id=i, radius=0.1)
        n.position.x = float(i)
    for a, b in links:
        s.skeleton.links.add(a=a, b=b)
    s.skeleton.next_id = max(node_ids) + 1
    return e


def _move(revision, node, x_before, x_after):
    e = documents_pb2.WatchEvent()
    c = e.change
    c.revision = revision
    ch = c.delta.changed_nodes.add()
    ch.before.id = ch.after.id = node
    ch.before.radius = ch.after.radius = 0.1
    ch.before.position.x, ch.after.position.x = x_before, x_after
    return e


def _add(revision, node, anchor):
    e = documents_pb2.WatchEvent()
    c = e.change
    c.revision = revision
    n = c.delta.added_nodes.add(id=node, radius=0.1)
    n.position.x = float(node)
    c.delta.added_links.add(a=min(node, anchor), b=max(node, anchor))
    c.delta.next_id = node + 1
    return e


def _run_scripted(scripts, until_revision):
    stub = _FakeStub(scripts)
    replica = Replica(stub, "doc", ())
    replica.start()
    try:
        assert replica.wait(until_revision, timeout=10)
        return replica, stub, replica.state()
    finally:
        replica.close()


def test_gap_resubscribes_from_the_last_applied_revision():
    scripts = [
        [_snapshot(1, [0, 1], [(0, 1)]), _move(2, 1, 1.0, 1.5), _move(4, 1, 2.0, 2.5)],
        [_move(3, 1, 1.5, 2.0), _move(4, 1, 2.0, 2.5)],
    ]
    replica, stub, state = _run_scripted(scripts, 4)
    assert stub.requests[:2] == [0, 2]
    assert replica.gaps == 1
    assert state.revision == 4 and state.nodes[1].position.x == 2.5


def test_duplicate_changes_are_ignored():
    scripts = [[_snapshot(3, [0, 1], [(0, 1)]), _move(2, 1, 0.0, 9.0), _move(3, 1, 0.0, 9.0),
                _add(4, 2, 1)]]
    replica, stub, state = _run_scripted(scripts, 4)
    assert stub.requests == [0] and replica.gaps == 0
    assert state.nodes[1].position.x == 1.0 and (1, 2) in state.links
    assert state.next_id == 3


def test_misfitting_delta_asks_for_a_snapshot():
    scripts = [
        [_snapshot(1, [0, 1], [(0, 1)]), _add(2, 1, 0)],  # node 1 exists already
        [_snapshot(2, [0, 1, 5], [(0, 1), (1, 5)])],
    ]
    replica, stub, state = _run_scripted(scripts, 2)
    assert stub.requests[:2] == [0, 0]  # from 0: a snapshot, not a resume
    assert sorted(state.nodes) == [0, 1, 5] and replica.resyncs == 1


def test_broken_stream_reconnects_and_resumes():
    scripts = [
        [_snapshot(1, [0, 1], [(0, 1)]), _move(2, 1, 1.0, 3.0),
         _Error(grpc.StatusCode.UNAVAILABLE)],
        [_Error(grpc.StatusCode.UNAVAILABLE)],
        [_move(3, 1, 3.0, 4.0)],
    ]
    replica, stub, state = _run_scripted(scripts, 3)
    assert stub.requests[:3] == [0, 2, 2]
    assert replica.reconnects >= 2 and state.nodes[1].position.x == 4.0


def test_heartbeats_ahead_of_the_replica_trigger_a_resubscription():
    hb = documents_pb2.WatchEvent()
    hb.heartbeat.revision = 5
    scripts = [
        [_snapshot(1, [0, 1], [(0, 1)]), hb, hb],
        [_snapshot(5, [0, 1, 2], [(0, 1), (1, 2)])],
    ]
    replica, stub, state = _run_scripted(scripts, 5)
    assert stub.requests[:2] == [0, 1]
    assert state.revision == 5 and len(state.nodes) == 3
