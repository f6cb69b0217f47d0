"""A document's replica, kept current by the change feed.

A background thread holds one ``DocumentService.Watch`` stream open: the
first event is a snapshot (or, when resuming, the changes missed since the
replica's revision), then every committed change, applied in revision order.

* A change whose revision is not the next one (a gap) or whose delta does not
  fit the replica makes the thread resubscribe from its revision (the server
  sends the missed changes, or a snapshot when they are no longer retained;
  after a delta that did not fit it asks for a snapshot).
* A RESYNC snapshot (the server found the watcher too slow) replaces the
  state.
* A heartbeat ahead of the replica twice in a row is treated as a gap.
* When the stream breaks (server restart, network), the thread reconnects
  with growing back-off (50 ms up to 2 s) and resumes from its revision.
* Permanent refusals (NOT_FOUND, PERMISSION_DENIED, UNAUTHENTICATED,
  INVALID_ARGUMENT) stop the thread; waiting on the replica then raises the
  error.

Every node of the replica carries its degree (``Node.degree``, the number of
its links, and so ``Node.kind``): set from the snapshot's links, and changed
by each delta for the ends of the links it removes and adds (an added node
starts at 0, a changed node keeps its degree), so keeping it costs O(delta).

Reads never block the feed for long: :meth:`Replica.state` hands out the
current dict and set read-only and marks them shared; the next change copies
them before changing them (copy on write), so what a reader holds is a
consistent snapshot at one revision that never changes under it. Until that
change, every read gets the same SkeletonState, so that its NumPy arrays are
made once per revision.
"""

import threading
import time
from typing import Optional

import grpc

from skeletonlab import errors
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab.model import (LinkSet, SkeletonState, _freeze, degrees, link_from_proto,
                               node_from_proto)

__all__ = ["Replica"]

_PERMANENT = {
    grpc.StatusCode.NOT_FOUND, grpc.StatusCode.PERMISSION_DENIED,
    grpc.StatusCode.UNAUTHENTICATED, grpc.StatusCode.INVALID_ARGUMENT,
}
_MIN_BACKOFF_S = 0.05
_MAX_BACKOFF_S = 2.0


class _DeltaMismatch(Exception):
    """A delta refers to nodes or links the replica does not hold."""


class Replica:
    """The live copy of one document's skeleton (see the module docstring).

    Args:
        stub: a DocumentServiceStub.
        document_id: the document to follow.
        metadata: call metadata (user, token).

    Attributes:
        reconnects: how many times the stream was re-established after breaking.
        resyncs: how many snapshots replaced the state after the first one.
        gaps: how many gaps or misfitting deltas were detected.
    """

    def __init__(self, stub, document_id: str, metadata):
        self._stub = stub
        self._id = document_id
        self._metadata = metadata
        self._cond = threading.Condition()
        self._nodes = {}
        self._links = set()
        self._shared = False
        self._state: Optional[SkeletonState] = None  # handed out, until the next change
        self._revision: Optional[int] = None
        self._next_id = 0
        self._error: Optional[errors.Error] = None
        self._closed = False
        self._call = None
        self._force_snapshot = False
        self._heartbeats_ahead = 0
        self._thread: Optional[threading.Thread] = None
        self.reconnects = 0
        self.resyncs = 0
        self.gaps = 0

    # ------------------------------------------------------------ public

    def start(self) -> None:
        """Starts the feed thread (once)."""
        with self._cond:
            if self._thread is not None:
                return
            self._thread = threading.Thread(target=self._run, daemon=True,
                                            name=f"skeletonlab-replica-{self._id}")
            self._thread.start()

    def close(self, timeout: float = 5.0) -> None:
        """Stops the feed thread; the last state stays readable."""
        with self._cond:
            self._closed = True
            call = self._call
            self._cond.notify_all()
        if call is not None:
            call.cancel()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout)

    @property
    def running(self) -> bool:
        """True while the feed thread runs."""
        return self._thread is not None and self._thread.is_alive()

    @property
    def revision(self) -> Optional[int]:
        """The revision the replica reflects (None before the first snapshot)."""
        with self._cond:
            return self._revision

    def state(self) -> SkeletonState:
        """The current skeleton, read-only and consistent (one revision).

        Raises the feed's error if it stopped before the first snapshot.
        """
        with self._cond:
            if self._revision is None and self._error is not None:
                raise self._error
            if self._state is None:
                self._shared = True
                self._state = SkeletonState(self._revision or 0, _freeze(self._nodes),
                                            LinkSet(self._links), self._next_id)
            return self._state

    def wait(self, revision: int, timeout: Optional[float]) -> bool:
        """Waits until the replica reflects `revision` or later.

        Returns False on timeout; raises the feed's error if it stopped.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._cond:
            while self._revision is None or self._revision < revision:
                if self._error is not None:
                    raise self._error
                if self._closed:
                    raise errors.Cancelled("the replica was closed", reason="CLOSED")
                remaining = None if deadline is None else deadline - time.monotonic()
                if remaining is not None and remaining <= 0:
                    return False
                self._cond.wait(remaining if remaining is not None else 1.0)
            return True

    # ------------------------------------------------------------ the feed

    def _run(self) -> None:
        backoff = _MIN_BACKOFF_S
        first = True
        while True:
            with self._cond:
                if self._closed:
                    return
                from_revision = 0 if (self._force_snapshot or self._revision is None) \
                    else self._revision
                self._force_snapshot = False
                self._heartbeats_ahead = 0
                request = documents_pb2.WatchRequest(id=self._id, from_revision=from_revision)
                try:
                    call = self._stub.Watch(request, metadata=self._metadata)
                except ValueError as e:  # the channel was closed
                    self._error = errors.Cancelled(f"the connection was closed: {e}",
                                                   reason="CLOSED")
                    self._cond.notify_all()
                    return
                self._call = call
            if not first:
                self.reconnects += 1
            first = False
            received = False
            try:
                for event in call:
                    received = True
                    backoff = _MIN_BACKOFF_S
                    if not self._handle(event):
                        call.cancel()
                        break
            except grpc.RpcError as e:
                with self._cond:
                    if self._closed:
                        return
                code = e.code()
                if code in _PERMANENT:
                    with self._cond:
                        self._error = errors.from_rpc_error(e)
                        self._cond.notify_all()
                    return
            with self._cond:
                if self._closed:
                    return
            if not received:
                time.sleep(backoff)
                backoff = min(backoff * 2, _MAX_BACKOFF_S)

    def _handle(self, event) -> bool:
        """Applies one event; False asks for a resubscription."""
        which = event.WhichOneof("event")
        with self._cond:
            if which == "snapshot":
                s = event.snapshot
                if self._revision is not None:
                    self.resyncs += 1
                self._links = {link_from_proto(l) for l in s.skeleton.links}
                degree = degrees((n.id for n in s.skeleton.nodes), self._links)
                self._nodes = {n.id: node_from_proto(n, degree[n.id]) for n in s.skeleton.nodes}
                self._next_id = s.skeleton.next_id
                self._shared = False
                self._state = None
                self._revision = s.revision
                self._cond.notify_all()
                return True
            if which == "change":
                c = event.change
                if self._revision is not None and c.revision <= self._revision:
                    return True  # already contained in what we hold
                if self._revision is None or c.revision != self._revision + 1:
                    self.gaps += 1
                    return False
                try:
                    self._apply(c.delta)
                except _DeltaMismatch:
                    self.gaps += 1
                    self._force_snapshot = True
                    return False
                self._revision = c.revision
                self._state = None
                self._cond.notify_all()
                return True
            if which == "heartbeat":
                if self._revision is not None and event.heartbeat.revision > self._revision:
                    self._heartbeats_ahead += 1
                    if self._heartbeats_ahead >= 2:
                        self.gaps += 1
                        return False
                else:
                    self._heartbeats_ahead = 0
                return True
            return True  # presence and comment events do not change the skeleton

    def _apply(self, delta) -> None:
        """Applies a delta in the documented order (REQUIRES: lock held).

        Checks everything first, so a misfitting delta changes nothing.
        """
        nodes, links = self._nodes, self._links
        removed_links = [link_from_proto(l) for l in delta.removed_links]
        added_links = [link_from_proto(l) for l in delta.added_links]
        for link in removed_links:
            if link not in links:
                raise _DeltaMismatch()
        removed_ids = {n.id for n in delta.removed_nodes}
        for nid in removed_ids:
            if nid not in nodes:
                raise _DeltaMismatch()
        for n in delta.added_nodes:
            if n.id in nodes and n.id not in removed_ids:
                raise _DeltaMismatch()
        added_ids = {n.id for n in delta.added_nodes}
        for ch in delta.changed_nodes:
            if ch.after.id not in nodes and ch.after.id not in added_ids:
                raise _DeltaMismatch()
        if self._shared:
            nodes, links = dict(nodes), set(links)
            self._shared = False
        def relink(nid, by):  # the degree of a link's end changes by `by`
            node = nodes.get(nid)
            if node is not None:
                nodes[nid] = node._replace(degree=(node.degree or 0) + by)

        for link in removed_links:
            links.discard(link)
            relink(link[0], -1)
            relink(link[1], -1)
        for nid in removed_ids:
            del nodes[nid]
        for n in delta.added_nodes:
            nodes[n.id] = node_from_proto(n, 0)
        for ch in delta.changed_nodes:
            before = nodes.get(ch.after.id)
            nodes[ch.after.id] = node_from_proto(ch.after, before.degree if before else 0)
        for link in added_links:
            if link not in links:
                links.add(link)
                relink(link[0], 1)
                relink(link[1], 1)
        if delta.next_id:
            self._next_id = delta.next_id
        self._nodes, self._links = nodes, links
