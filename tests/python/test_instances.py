"""Several skeletonlab-server instances on one PostgreSQL, end to end: a real
PostgreSQL 15 (tests/testing/postgres_server.py), real server processes with
--store and short leases, the Python package as the client.

- Two and three instances serve one document: edits through each, watchers
  through each converge; listing, comments, shares and per-user undo are the
  same from every instance.
- kill -9 of the holder under load from four writers: another instance takes
  the document over within seconds, no acknowledged edit is lost (each once),
  and the undo stacks are there.
- SIGSTOP of the holder past its lease: another instance takes over (and
  watchers piped through it to the paused one resume on its copy); after
  SIGCONT the paused instance hands the document over and its callers are
  served by the new holder: one history, no fork.
Fails (never skips) when PostgreSQL cannot start."""
import os
import signal
import sys
import threading
import time

import pytest

import skeletonlab
from conftest import start_server, stop_server, star_nodes

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "testing"))
from postgres_server import Postgres  # noqa: E402

LEASE_S = 1.5
ARGS = ("--lease-seconds", str(LEASE_S))


@pytest.fixture(scope="module")
def postgres():
    pg = Postgres()
    yield pg
    pg.stop()


@pytest.fixture
def instances(postgres, request):
    """instances(n) -> n servers on one new database."""
    started = []

    def make(n):
        uri = postgres.uri("instances_%d" % len(request.node.name.encode()) +
                           "_%d" % int(time.monotonic() * 1000))
        for _ in range(n):
            started.append(start_server(ARGS, store=uri))
        return started[-n:]

    yield make
    for s in started:
        if s.process and s.process.poll() is None:
            try:
                os.kill(s.process.pid, signal.SIGCONT)
            except OSError:
                pass
        stop_server(s)


def positions(doc):
    state = doc.snapshot()
    return state.revision, {i: tuple(n.position) for i, n in state.nodes.items()}


def test_instances_serve_one_document_and_watchers_converge(instances):
    a, b, c = instances(3)
    clients = [skeletonlab.connect(s.address, user="alice") for s in (a, b, c)]
    bob = skeletonlab.connect(b.address, user="bob")
    try:
        nodes, links = star_nodes()
        created = clients[0].create("shared", nodes=nodes, links=links)  # held by a
        docs = [created] + [cl.open(created.id) for cl in clients[1:]]  # watched through b, c
        # Edits through every instance, in turns.
        last = 0
        for i in range(12):
            r = docs[i % 3].move(nodes=[1 + i % 9], translation=(0.25, 0.0, 0.0))
            assert r.committed
            assert r.revision == last + 1  # one history, whoever takes the call
            last = r.revision
        for d in docs:
            d.sync(last, timeout=20)
        seen = [positions(d) for d in docs]
        assert all(s == seen[0] for s in seen), seen
        assert seen[0][0] == last
        # Listing, comments, shares, undo: the same from every instance.
        comment = docs[2].comment("reviewed through c", node=4)
        created.share("bob", "editor")
        for cl in clients:
            (info,) = [d for d in cl.documents() if d.id == created.id]
            assert info.revision == last
            assert cl.open(created.id, live=False).members() == {"alice": "owner",
                                                                   "bob": "editor"}
            assert [x.id for x in cl.open(created.id, live=False).comments()] == [comment.id]
        bob_doc = bob.open(created.id, live=False)
        moved = bob_doc.move(nodes=[5], translation=(0.0, 0.0, 2.0))
        # alice's undo, through c, undoes alice's last edit, not bob's.
        undone = docs[2].undo()
        assert undone.step_revision == last
        undone_bob = bob_doc.undo()
        assert undone_bob.step_revision == moved.revision
        final = undone_bob.revision
        for d in docs:
            d.sync(final, timeout=20)
        seen = [positions(d) for d in docs]
        assert all(s == seen[0] for s in seen)
        history = [h.revision for h in clients[1].open(created.id, live=False).history()]
        assert sorted(history) == list(range(0, final + 1))
    finally:
        for cl in clients + [bob]:
            cl.close()


class Writer(threading.Thread):
    """Moves its own two nodes with a request id per edit, retrying an edit
    (same id) until it is acknowledged: what it records is exactly what was
    acknowledged. (Own nodes: each writer's undo is its own to take back.)"""

    def __init__(self, target, user, doc_id, stop, nodes, pace=0.0):
        super().__init__(daemon=True)
        self.nodes = nodes
        self.pace = pace
        self.client = skeletonlab.connect(target, user=user)
        self.user = user
        self.doc_id = doc_id
        self.stop = stop
        self.acked = []  # (request id, revision, acknowledged at)
        self.failures = 0
        self.error = None

    def run(self):
        try:
            doc = self.client.open(self.doc_id, live=False)
            k = 0
            while not self.stop.is_set():
                rid = "%s-%d" % (self.user, k)
                give_up = time.monotonic() + 30
                while True:
                    try:
                        r = doc.move(nodes=[self.nodes[k % 2]], translation=(0.0, 0.01, 0.0),
                                     request_id=rid, timeout=2)
                        self.acked.append((rid, r.revision, time.monotonic()))
                        time.sleep(self.pace)
                        break
                    except (skeletonlab.Unavailable, skeletonlab.DeadlineExceeded,
                            skeletonlab.Cancelled):
                        self.failures += 1
                        if time.monotonic() > give_up:
                            raise
                        time.sleep(0.05)
                k += 1
        except Exception as e:  # reported by the test
            self.error = e
        finally:
            self.client.close()


def create_on(server, name):
    """A new star document, made through `server` (which holds it)."""
    with skeletonlab.connect(server.address, user="owner") as owner:
        nodes, links = star_nodes()
        return owner.create(name, nodes=nodes, links=links).id


def stop_writers(stop, writers):
    stop.set()
    for w in writers:
        w.join(60)
        assert w.error is None, "%s: %r" % (w.user, w.error)


def run_writers(targets, doc_id, users, pace=0.0):
    stop = threading.Event()
    writers = [Writer(t, u, doc_id, stop, (1 + 2 * i, 2 + 2 * i), pace)
               for i, (t, u) in enumerate(zip(targets, users))]
    for w in writers:
        w.start()
    return stop, writers


def check_one_history(reader, doc_id, writers):
    """Every acknowledged edit is in the history once, by its writer, and the
    history is one line of revisions."""
    doc = reader.open(doc_id, live=False)
    history = doc.history()
    revisions = sorted(h.revision for h in history)
    assert revisions == list(range(0, revisions[-1] + 1)), "a gap or a fork in " + str(revisions)
    by_revision = {h.revision: h for h in history}
    acked = [(w.user, rid, rev) for w in writers for rid, rev, _ in w.acked]
    assert len({rev for _, _, rev in acked}) == len(acked), "two acknowledgements, one revision"
    for user, rid, rev in acked:
        assert by_revision[rev].author == user and by_revision[rev].op == "move", (rid, rev)
    # Nothing but the acknowledged edits (and the creation): no edit twice.
    edits = [h for h in history if h.kind == "edit"]
    unacked = sorted(h.revision for h in edits if h.revision not in {rev for _, _, rev in acked})
    assert not unacked, "edits nobody acknowledged: %s" % [
        (r, by_revision[r].author, by_revision[r].time_ms,
         [(u, rid, rev) for u, rid, rev in acked if u == by_revision[r].author and
          abs(rev - r) < 4]) for r in unacked]
    assert len(edits) == len(acked)
    return doc


def test_kill_9_of_the_holder_loses_no_acknowledged_edit(instances):
    a, b = instances(2)
    doc_id = create_on(a, "under load")
    # Four writers: two reaching a first, two b first; each falls back to the
    # other instance when its first is gone.
    ab = "ipv4:%s,%s" % (a.address, b.address)
    ba = "ipv4:%s,%s" % (b.address, a.address)
    users = ["w0", "w1", "w2", "w3"]
    stop, writers = run_writers([ab, ab, ba, ba], doc_id, users)
    time.sleep(1.5)
    assert all(w.acked for w in writers), [w.error for w in writers]
    a.process.send_signal(signal.SIGKILL)
    a.process.wait()
    killed = time.monotonic()
    time.sleep(LEASE_S + 4)
    stop_writers(stop, writers)
    after = [t for w in writers for _, _, t in w.acked if t > killed]
    assert after, "no edit was acknowledged after the holder died"
    takeover = min(after) - killed
    assert takeover < 15, "the next edit took %.1f s" % takeover
    print("takeover after kill -9: %.2f s (lease %.1f s)" % (takeover, LEASE_S))
    with skeletonlab.connect(b.address) as reader:
        check_one_history(reader, doc_id, writers)
    # Every writer's undo stack survived: its undo undoes its last edit.
    for w in writers:
        with skeletonlab.connect(b.address, user=w.user) as cl:
            undone = cl.open(doc_id, live=False).undo()
            assert undone.step_revision == w.acked[-1][1], w.user
    assert "document handed over" not in b.log()  # b never held and lost it


def test_a_paused_holder_is_fenced_and_its_callers_served_by_the_new_holder(instances):
    a, b = instances(2)
    doc_id = create_on(a, "paused")
    # Writers on a only, on b only, and one on both. The ones on a retry an
    # edit for the whole pause; paced, the others make fewer revisions
    # meanwhile than the server keeps request ids for (the last 1 000), so
    # the retry is recognized.
    ab = "ipv4:%s,%s" % (a.address, b.address)
    stop, writers = run_writers([a.address, b.address, ab], doc_id, ["on-a", "on-b", "on-ab"],
                                pace=0.01)
    watcher_client = skeletonlab.connect(b.address)
    watched = watcher_client.open(doc_id)  # a replica through b
    try:
        time.sleep(1.0)
        a.process.send_signal(signal.SIGSTOP)
        paused = time.monotonic()
        time.sleep(LEASE_S + 3.5)  # past the lease: b takes over on the next call
        on_b = [t for w in writers if w.user == "on-b" for _, _, t in w.acked if t > paused]
        assert on_b, "b did not take the document over while a was paused: %r" % (
            [(w.user, w.error, w.failures) for w in writers],)
        # The watcher through b was piped to a; b's takeover ended that pipe and
        # the replica resumed on b's copy, while a is still paused.
        last_on_b = max(rev for w in writers if w.user == "on-b" for _, rev, _ in w.acked)
        watched.sync(last_on_b, timeout=10)
        a.process.send_signal(signal.SIGCONT)
        time.sleep(2.5)  # a hands over, its callers go to b
        resumed = time.monotonic()
        time.sleep(1.5)
        stop_writers(stop, writers)
        on_a = [t for w in writers if w.user == "on-a" for _, _, t in w.acked if t > resumed]
        assert on_a, "a's callers were not served after it resumed"
        with skeletonlab.connect(b.address) as reader:
            doc = check_one_history(reader, doc_id, writers)
            final = doc.info().revision
        # Through a, the same document: a serves nothing from its stale copy.
        with skeletonlab.connect(a.address) as through_a:
            assert through_a.open(doc_id, live=False).info().revision == final
        watched.sync(final, timeout=20)
        with skeletonlab.connect(b.address) as reader:
            assert positions(watched) == positions(reader.open(doc_id))
    finally:
        watcher_client.close()
    assert "document handed over" in a.log(), a.log()
