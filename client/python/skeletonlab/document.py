"""Document: one skeleton document on the server, its replica and its operations.

A :class:`Document` is a handle: every method is a call to the server, and
``doc.nodes`` / ``doc.links`` read a local replica that the change feed keeps
current (see :mod:`skeletonlab.replica`).  After an operation that committed,
the method waits (up to ``doc.sync_timeout`` seconds) until the replica holds
the new revision, so a script reads its own writes.
"""

import os
import tempfile
import threading
from typing import Dict, Iterable, List, Optional

import grpc

from skeletonlab import errors
from skeletonlab._proto.v1 import collaboration_pb2
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab._proto.v1 import editing_pb2
from skeletonlab._proto.v1 import history_pb2
from skeletonlab._proto.v1 import meshes_pb2
from skeletonlab._proto.v1 import types_pb2
from skeletonlab.errors import bad_parameter
from skeletonlab.model import (CheckReport, Comment, Delta, DocumentInfo, ExportReport,
                               ImportReport, Mesh, NextUnreviewed, OpResult, Presence,
                               RestoreResult, ReviewStatus, Revision, Selection, SkeletonState,
                               UndoResult, enum_value, event_from_proto, format_name,
                               format_value, link_to_proto, node_ids, node_type,
                               read_revision, skeleton_from_proto)
from skeletonlab.operations import Operations
from skeletonlab.replica import Replica

__all__ = ["Document", "Batch", "Watch"]

_APPLY_OPTIONS = ("expected_revision", "request_id", "validate_only", "merge_key",
                  "progress", "timeout")


def _check_options(options):
    unknown = set(options) - set(_APPLY_OPTIONS)
    if unknown:
        noun = "parameter" if len(unknown) == 1 else "parameters"
        raise bad_parameter(f"unknown {noun} {', '.join(sorted(unknown))}; the options are "
                            f"{', '.join(_APPLY_OPTIONS)}")


class Document(Operations):
    """A skeleton document on the server.

    Get one from :meth:`Client.open`, :meth:`Client.create`,
    :meth:`Client.import_file` or :meth:`Client.extract`.

    Attributes:
        id: the document's server-given id.
        import_report: the ImportReport when the document came from an import
            or an extraction, else None.
        sync_timeout: seconds an operation waits for the replica to show its
            result (default 10; 0 disables the wait).

    Reads that take a ``revision`` (info, skeleton, check, export) read the
    current revision for None, and any past one by its number (0 is the
    document as created).
    """

    def __init__(self, client, info: DocumentInfo, import_report: Optional[ImportReport] = None):
        self._client = client
        self.id = info.id
        self._info = info
        self._known_revision = info.revision
        self.import_report = import_report
        self.sync_timeout = 10.0
        self._replica: Optional[Replica] = None
        self._replica_lock = threading.Lock()
        self._batches = threading.local()

    def __repr__(self) -> str:
        return f"<skeletonlab.Document {self.id} {self.name!r} revision {self.revision}>"

    def __enter__(self) -> "Document":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Stops the replica's feed (the document stays on the server)."""
        with self._replica_lock:
            replica, self._replica = self._replica, None
        if replica is not None:
            replica.close()
        self._client._forget(self)

    # ------------------------------------------------------------ state

    @property
    def name(self) -> str:
        """The document's name (as of the last metadata read)."""
        return self._info.name

    @property
    def revision(self) -> int:
        """The revision the replica reflects (the latest known revision when
        the replica is not running)."""
        replica = self._replica
        if replica is not None and replica.revision is not None:
            return max(replica.revision, 0)
        return self._known_revision

    @property
    def nodes(self):
        """The replica's nodes: a read-only mapping id -> Node at one revision
        (each with its type, tags, lock and degree, so ``doc.nodes[3].kind``)."""
        return self.live().state().nodes

    @property
    def links(self):
        """The replica's links: a read-only set of (a, b) with a < b."""
        return self.live().state().links

    def snapshot(self) -> SkeletonState:
        """The replica's nodes, links and revision, consistent with each other
        (and its NumPy arrays: ``snapshot().positions``, ...)."""
        return self.live().state()

    # The replica as NumPy arrays. Each property reads the replica's current
    # revision; to have several arrays surely from one revision while others
    # edit, take ``s = doc.snapshot()`` once and read ``s.positions``,
    # ``s.radii``, ... from it.

    @property
    def node_ids(self):
        """The replica's node ids, increasing: a NumPy array of n uint64, the
        row order of :attr:`positions` and :attr:`radii` (ImportError without
        NumPy)."""
        return self.snapshot().node_ids

    @property
    def positions(self):
        """The replica's node positions: an n x 3 float64 NumPy array, rows in
        the order of :attr:`node_ids` (read-only; ImportError without NumPy)."""
        return self.snapshot().positions

    @property
    def radii(self):
        """The replica's node radii: a NumPy array of n float64 in the order
        of :attr:`node_ids` (read-only; ImportError without NumPy)."""
        return self.snapshot().radii

    @property
    def link_array(self):
        """The replica's links: an m x 2 uint64 NumPy array of node ids
        (a, b), a < b, rows sorted (read-only; ImportError without NumPy)."""
        return self.snapshot().link_array

    @property
    def link_rows(self):
        """The replica's links as row numbers into :attr:`positions` and
        :attr:`radii`: an m x 2 int64 NumPy array in the order of
        :attr:`link_array` (``doc.positions[doc.link_rows]`` gives the
        segments' ends)."""
        return self.snapshot().link_rows

    def live(self, timeout: float = 30.0) -> Replica:
        """Starts the replica if needed (waiting for its first snapshot) and
        returns it."""
        with self._replica_lock:
            replica = self._replica
            if replica is None:
                replica = Replica(self._client._documents, self.id, self._client._metadata)
                self._replica = replica
                self._client._track(self)
                replica.start()
        if not replica.wait(0, timeout):
            raise errors.DeadlineExceeded(
                f"no snapshot of document {self.id} within {timeout} s", reason="NO_SNAPSHOT")
        return replica

    def sync(self, revision: Optional[int] = None, timeout: float = 30.0) -> int:
        """Waits until the replica reflects `revision` (default: the server's
        current revision) and returns the replica's revision.

        Raises DeadlineExceeded when it does not within `timeout` seconds.
        """
        replica = self.live(timeout)
        if revision is None:
            revision = self.info().revision
        if not replica.wait(revision, timeout):
            raise errors.DeadlineExceeded(
                f"the replica of {self.id} is at revision {replica.revision}, not {revision}, "
                f"after {timeout} s", reason="REPLICA_BEHIND")
        return replica.revision

    def info(self, revision: Optional[int] = None) -> DocumentInfo:
        """The document's metadata (counts, mesh, owner, role) at the current
        or a past revision."""
        req = documents_pb2.GetDocumentRequest(id=self.id, view=documents_pb2.BASIC,
                                               **read_revision(revision))
        resp = self._client._call(self._client._documents.GetDocument, req)
        info = DocumentInfo.from_proto(resp.document)
        if revision is None:
            self._info = info
            self._seen(info.revision)
        return info

    def skeleton(self, revision: Optional[int] = None) -> SkeletonState:
        """The skeleton read from the server (not the replica), at the
        current or a past revision."""
        req = documents_pb2.GetDocumentRequest(id=self.id, view=documents_pb2.FULL,
                                               **read_revision(revision))
        resp = self._client._call(self._client._documents.GetDocument, req)
        return skeleton_from_proto(resp.skeleton, resp.revision)

    def _seen(self, revision: int) -> None:
        if revision > self._known_revision:
            self._known_revision = revision

    def _after_commit(self, revision: int) -> None:
        self._seen(revision)
        replica = self._replica
        if replica is not None and self.sync_timeout:
            try:
                replica.wait(revision, self.sync_timeout)
            except errors.Error:
                pass  # the edit is committed; the replica's error shows on the next read

    # ------------------------------------------------------------ editing

    def _submit(self, command, options):
        stack = getattr(self._batches, "stack", None)
        if stack:
            return stack[-1]._submit(command, options)
        return self._apply([command], options)

    def _apply(self, commands, options) -> OpResult:
        _check_options(options)
        req = editing_pb2.ApplyCommandsRequest(document=self.id)
        req.commands.extend(commands)
        if options.get("expected_revision") is not None:
            req.expected_revision = int(options["expected_revision"])
        if options.get("request_id"):
            req.request_id = str(options["request_id"])
        req.validate_only = bool(options.get("validate_only", False))
        if options.get("merge_key"):
            req.merge_key = str(options["merge_key"])
        progress = options.get("progress")
        timeout = options.get("timeout")
        edits = self._client._edits
        if progress is None:
            resp = self._client._call(edits.ApplyCommands, req, timeout=timeout)
        else:
            resp = self._client._stream_to_result(
                edits.ApplyCommandsWithProgress(req, metadata=self._client._metadata,
                                                timeout=timeout), progress)
        result = OpResult.from_proto(resp)
        if result.committed:
            self._after_commit(result.revision)
        return result

    def apply(self, commands: Iterable[dict], **options) -> OpResult:
        """Applies a list of operations as one batch (one revision, one undo
        step), each a dict ``{"op": "resample", "all": True, "count": 8}``
        (operation names as in the CLI, "remove-spurious", or as method names).

        Options: ``expected_revision`` (Aborted if the document moved on),
        ``request_id`` (a retry returns the first result), ``validate_only``
        (compute the delta without committing), ``merge_key`` (consecutive
        batches with the same key are one undo step), ``progress`` (a callable
        receiving Progress; raise from it to cancel), ``timeout`` (seconds).
        """
        with self.batch(**options) as batch:
            for entry in commands:
                params = dict(entry)
                op = params.pop("op", None)
                if op is None:
                    raise bad_parameter(f"a recipe entry needs an 'op': {entry!r}")
                batch.command(op, **params)
        return batch.result

    def batch(self, **options) -> "Batch":
        """A context manager collecting operations into one batch: one
        revision and one undo step, all or nothing.

        Inside ``with doc.batch() as b:``, call operations on ``b`` or on
        ``doc`` itself (from the same thread); they return None and are
        committed when the block ends without an exception (an exception
        discards them). ``b.result`` then holds the OpResult. Takes the
        options of :meth:`apply`.
        """
        _check_options(options)
        return Batch(self, options)

    def undo(self, expected_revision: Optional[int] = None) -> UndoResult:
        """Reverts the caller's latest step as a new revision.

        FailedPrecondition NOTHING_TO_UNDO, or UNDO_CONFLICT when another user
        changed a node the step touched (``err.conflicts`` says who, when).
        """
        return self._undo_redo(self._client._edits.Undo, expected_revision)

    def redo(self, expected_revision: Optional[int] = None) -> UndoResult:
        """Re-applies the caller's latest undone step (NOTHING_TO_REDO,
        REDO_CONFLICT); a new edit clears the redo steps."""
        return self._undo_redo(self._client._edits.Redo, expected_revision)

    def _undo_redo(self, method, expected_revision) -> UndoResult:
        req = editing_pb2.UndoRequest(document=self.id)
        if expected_revision is not None:
            req.expected_revision = int(expected_revision)
        result = UndoResult.from_proto(self._client._call(method, req))
        self._after_commit(result.revision)
        return result

    def check(self, revision: Optional[int] = None) -> CheckReport:
        """The quality report (read-only; uses the attached mesh when there is one)."""
        req = editing_pb2.CheckDocumentRequest(document=self.id, **read_revision(revision))
        return CheckReport.from_proto(self._client._call(self._client._edits.CheckDocument, req))

    # ------------------------------------------------------------ history

    def history(self, limit: Optional[int] = None, include_deltas: bool = False,
                annotations: bool = False) -> List[Revision]:
        """Committed revisions, newest first (at most `limit` entries). With
        `annotations`, comment and review changes too (kinds "comment" and
        "review"), each after the revision that was current when it was
        made, like the CLI's ``log``."""
        out: List[Revision] = []
        token = ""
        while limit is None or len(out) < limit:
            size = 1000 if limit is None else min(1000, limit - len(out))
            req = history_pb2.ListRevisionsRequest(document=self.id, page_size=size,
                                                   page_token=token,
                                                   include_deltas=include_deltas,
                                                   include_annotations=bool(annotations))
            resp = self._client._call(self._client._history.ListRevisions, req)
            out.extend(Revision.from_proto(r, include_deltas) for r in resp.revisions)
            token = resp.next_page_token
            if not token or not resp.revisions:
                break
        return out

    def restore(self, revision: int) -> RestoreResult:
        """Makes a past revision's skeleton current as a new revision (one
        undo step of the caller); history is never rewritten. Comments and
        review marks stay as they are: marks on the nodes the restore changes
        go stale like after any edit."""
        req = history_pb2.RestoreRevisionRequest(document=self.id, revision=int(revision))
        resp = self._client._call(self._client._history.RestoreRevision, req)
        self._after_commit(resp.revision)
        return RestoreResult(resp.revision, Delta.from_proto(resp.delta))

    # ------------------------------------------------------------ selection

    def select(self, nodes=None, branches=None, *, mode: str = "replace",
               branch_nodes: bool = False, kind: Optional[str] = None, all: bool = False,
               all_branches: bool = False, none: bool = False, type=None,
               tag: Optional[str] = None) -> Selection:
        """Changes the caller's selection (one selection step, seen by others
        as presence). Exactly one target: `nodes`, `branches` (to the branch
        selection, or with `branch_nodes` every node of them), `kind` ("leaf",
        "joint", "branching", "articulation", "isolated"), `type` (every node
        of an SWC type: a number, or a name such as "soma"), `tag` (every node
        carrying the tag), `all` nodes, `all_branches`, or `none`. `mode`:
        "replace", "add", "remove", "toggle".
        """
        req = collaboration_pb2.SetSelectionRequest(document=self.id)
        req.mode = enum_value(collaboration_pb2.SetSelectionRequest.Mode, mode, "mode")
        req.nodes.extend(node_ids(nodes))
        for b in branches or ():
            link_to_proto(b, req.branches.add())
        req.branch_nodes = bool(branch_nodes)
        if kind is not None:
            req.kind = enum_value(types_pb2.NodeKind, kind, "kind")
        if type is not None:
            req.type = node_type(type, "type")
        if tag is not None:
            if not isinstance(tag, str) or not tag:
                raise bad_parameter(f"tag is a non-empty str, got {tag!r}")
            req.tag = tag
        req.all = bool(all)
        req.all_branches = bool(all_branches)
        req.none = bool(none)
        return Selection.from_proto(
            self._client._call(self._client._collaboration.SetSelection, req))

    def selection(self) -> Selection:
        """The caller's current selection."""
        return self._selection_call(self._client._collaboration.GetSelection)

    def undo_selection(self) -> Selection:
        """Undoes the caller's last selection change (FailedPrecondition NOTHING_TO_UNDO)."""
        return self._selection_call(self._client._collaboration.UndoSelection)

    def redo_selection(self) -> Selection:
        """Redoes the caller's last undone selection change (NOTHING_TO_REDO)."""
        return self._selection_call(self._client._collaboration.RedoSelection)

    def _selection_call(self, method) -> Selection:
        req = collaboration_pb2.SelectionHistoryRequest(document=self.id)
        return Selection.from_proto(self._client._call(method, req))

    def presence(self) -> List[Presence]:
        """Who has the document open (watching) and their selections."""
        req = collaboration_pb2.ListPresenceRequest(document=self.id)
        resp = self._client._call(self._client._collaboration.ListPresence, req)
        return [Presence.from_proto(p) for p in resp.presence]

    # ------------------------------------------------------------ comments

    def comment(self, text: str, node: Optional[int] = None, branch=None,
                reply_to=None) -> Comment:
        """Adds a review comment on a node, a branch (any link of it, (a, b)
        or "a-b"), or (neither) the document; or, with `reply_to` (a Comment
        or its id), a reply in that comment's thread.

        A reply takes its thread's anchor and joins the thread of the comment
        it answers (its ``reply_to`` is the thread's first comment, also when
        answering a reply), so it gives no `node` or `branch`: the server
        refuses one that does with InvalidArgument, reason ANCHORED_REPLY.
        NotFound UNKNOWN_COMMENT for a `reply_to` that does not exist,
        UNKNOWN_NODE or UNKNOWN_BRANCH for a missing anchor.
        """
        req = collaboration_pb2.AddCommentRequest(document=self.id, text=text)
        if node is not None and branch is not None:
            raise bad_parameter("a comment is anchored to a node or a branch, not both")
        if node is not None:
            req.node = node_ids([node])[0]
        if branch is not None:
            link_to_proto(branch, req.branch)
        if reply_to is not None:
            req.reply_to = _comment_id(reply_to, "reply_to")
        return Comment.from_proto(self._client._call(self._client._collaboration.AddComment, req))

    def comments(self, include_resolved: bool = False,
                 author: Optional[str] = None,
                 revision: Optional[int] = None) -> List[Comment]:
        """The document's comments, oldest first: the open ones, or all with
        `include_resolved`; only those written by `author` when given.
        Replies are listed like other comments (``c.reply_to`` names their
        thread). With `revision`, the comments as they were while that
        revision was current (text, resolved state, anchors)."""
        req = collaboration_pb2.ListCommentsRequest(document=self.id,
                                                    include_resolved=include_resolved,
                                                    **read_revision(revision))
        if author is not None:
            if not isinstance(author, str) or not author:
                raise bad_parameter(f"author is a user name, got {author!r}")
            req.author = author
        resp = self._client._call(self._client._collaboration.ListComments, req)
        return [Comment.from_proto(c) for c in resp.comments]

    def edit_comment(self, comment, text: str) -> Comment:
        """Replaces a comment's text (PermissionDenied for another user's comment)."""
        req = collaboration_pb2.EditCommentRequest(document=self.id, comment=_comment_id(comment),
                                                   text=text)
        return Comment.from_proto(
            self._client._call(self._client._collaboration.EditComment, req))

    def resolve_comment(self, comment, resolved: bool = True) -> Comment:
        """Resolves (or with resolved=False re-opens) a comment."""
        req = collaboration_pb2.ResolveCommentRequest(document=self.id,
                                                      comment=_comment_id(comment),
                                                      resolved=resolved)
        return Comment.from_proto(
            self._client._call(self._client._collaboration.ResolveComment, req))

    def delete_comment(self, comment) -> None:
        """Deletes a comment (its author or the document's owner).
        FailedPrecondition HAS_REPLIES for a thread's first comment while it
        has replies: delete those first."""
        req = collaboration_pb2.DeleteCommentRequest(document=self.id,
                                                     comment=_comment_id(comment))
        self._client._call(self._client._collaboration.DeleteComment, req)

    # ------------------------------------------------------------ review

    def review(self, nodes=None, branch=None, all: bool = False) -> ReviewStatus:
        """Marks nodes reviewed by the caller at the current revision and
        returns the ReviewStatus after the change (its ``changed`` lists the
        nodes whose mark this call made or renewed).

        Exactly one target: `nodes` (node ids), `branch` (every node of a
        branch, named by any of its links or by its two end nodes: (a, b) or
        "a-b"), or `all` (every node); anything else raises InvalidArgument
        BAD_PARAMETER before anything is sent. Unknown nodes or branches:
        NotFound (UNKNOWN_NODE, with ``err.nodes``).

        A mark is an annotation, like a comment: it makes no revision (and
        no undo step), so reviewing never moves an editor's
        expected_revision. It goes stale when a later revision changes the
        node's position, radius, type, tags or links, or removes it (locking
        and the articulation flag do not); marking the node again makes it
        fresh. Watchers see a ReviewEvent. Any user who may comment may
        review, a viewer too.
        """
        req = self._review_request(nodes, branch, all, "review")
        return ReviewStatus.from_proto(
            self._client._call(self._client._collaboration.MarkReviewed, req))

    def clear_review(self, nodes=None, branch=None, all: bool = False) -> ReviewStatus:
        """Removes the caller's own review marks and returns the ReviewStatus
        after the change (``changed``: the nodes that had a mark). One
        target, as for :meth:`review`: `nodes` (ids of removed nodes too, to
        drop their stale marks), `branch`, or `all` (every mark of the
        caller, on nodes that are gone too)."""
        req = self._review_request(nodes, branch, all, "clear_review")
        return ReviewStatus.from_proto(
            self._client._call(self._client._collaboration.ClearReview, req))

    def _review_request(self, nodes, branch, all, what):
        if not isinstance(all, bool):
            raise bad_parameter(f"all is True or False, got {all!r}")
        ids = node_ids(nodes) if nodes is not None else None
        if nodes is not None and not ids:
            raise bad_parameter(f"{what}: nodes is empty; give node ids, a branch, or all=True")
        targets = (ids is not None) + (branch is not None) + all
        if targets != 1:
            raise bad_parameter(
                f"{what} takes exactly one target, nodes=, branch= or all=True; got "
                + ("none" if targets == 0 else "several"))
        req = collaboration_pb2.ReviewRequest(document=self.id, all=all)
        if ids:
            req.nodes.extend(ids)
        if branch is not None:
            link_to_proto(branch, req.branch)
        return req

    def review_status(self, revision: Optional[int] = None,
                      include_marks: bool = False) -> ReviewStatus:
        """Every user's review coverage (``status.coverage``: {user:
        fraction}), the team's (``status.any``: the fraction of nodes with a
        fresh mark of anyone) and the stale marks (``status.stale``: who
        changed which reviewed nodes at which revision). With `revision`, as
        they were while that revision was current, against its nodes; with
        `include_marks`, ``status.marks`` lists each user's fresh nodes."""
        req = collaboration_pb2.ReviewStatusRequest(document=self.id,
                                                    include_marks=bool(include_marks),
                                                    **read_revision(revision))
        return ReviewStatus.from_proto(
            self._client._call(self._client._collaboration.GetReviewStatus, req))

    def next_unreviewed(self, team: bool = False) -> Optional[NextUnreviewed]:
        """The next branch to review: the first branch, in a stable order (by
        canonical reference), with nodes the caller has no fresh mark on (with
        `team`: that nobody has a fresh mark on), then the isolated nodes.

        Returns a NextUnreviewed (``branch`` as (a, b), or None for an
        isolated node; ``nodes``, those not covered, in branch order;
        ``remaining``, how many branches are left, this one included), or
        None when every node is covered, so that a loop reads
        ``while (n := doc.next_unreviewed()) is not None: ...;
        doc.review(branch=n.branch)``.
        """
        if not isinstance(team, bool):
            raise bad_parameter(f"team is True or False, got {team!r}")
        req = collaboration_pb2.NextUnreviewedRequest(document=self.id, team=team)
        return NextUnreviewed.from_proto(
            self._client._call(self._client._collaboration.NextUnreviewed, req))

    # ------------------------------------------------------------ feed

    def watch(self, from_revision: int = 0, include_skeleton: bool = True,
              heartbeats: bool = False) -> "Watch":
        """The change feed as an iterator of events: a SnapshotEvent first
        (or, from a retained `from_revision`, the missed ChangeEvents), then
        every ChangeEvent, PresenceEvent, CommentEvent and ReviewEvent in
        order (HeartbeatEvents too with `heartbeats`); ``event.kind`` is
        "snapshot", "change", "presence", "comment", "review" or
        "heartbeat". Use it as a context manager
        or call ``close()`` to stop; the caller appears in the presence while
        it is open."""
        req = documents_pb2.WatchRequest(id=self.id, from_revision=int(from_revision),
                                         include_skeleton=bool(include_skeleton))
        call = self._client._documents.Watch(req, metadata=self._client._metadata)
        return Watch(call, heartbeats)

    # ------------------------------------------------------------ files

    def export(self, path, format: Optional[str] = None,
               revision: Optional[int] = None) -> ExportReport:
        """Writes the document (current or a past revision) to `path`;
        `format` defaults from the file name's extension. The file is replaced
        only once the whole export has arrived."""
        path = os.fspath(path)
        fmt = format_value(format, path, required=True)
        directory = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(prefix=".skeletonlab-export-", dir=directory)
        try:
            with os.fdopen(fd, "wb") as out:
                report = self._export(fmt, revision, out.write)
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        return ExportReport(path, *report)

    def export_bytes(self, format: str = "json", revision: Optional[int] = None):
        """The export as bytes: returns (data, ExportReport)."""
        chunks = []
        report = self._export(format_value(format, required=True), revision, chunks.append)
        return b"".join(chunks), ExportReport(None, *report)

    def to_swc(self, revision: Optional[int] = None) -> str:
        """The document (current or a past revision) as SWC text, made by the
        server's SWC export: every node with its id, type, position, radius
        and parent, and the header comments the document came with. What
        SWC cannot hold (tags, locks, the name) is left out; the report of
        ``export_bytes("swc")`` lists it. The way back is
        :meth:`Client.from_swc`."""
        data, _ = self.export_bytes("swc", revision)
        return data.decode("utf-8")

    def _export(self, fmt, revision, write):
        req = documents_pb2.ExportDocumentRequest(id=self.id, format=fmt,
                                                  **read_revision(revision))
        call = self._client._documents.ExportDocument(req, metadata=self._client._metadata)
        first = None
        size = 0
        try:
            for msg in call:
                if first is None:
                    first = msg.report
                if msg.chunk:
                    write(msg.chunk)
                    size += len(msg.chunk)
        except grpc.RpcError as e:
            raise errors.from_rpc_error(e) from None
        if first is None:
            raise errors.Internal("the export ended without a report", reason="EMPTY_EXPORT")
        return (format_name(first.format), first.nodes, first.links, list(first.lost),
                first.revision, size)

    # ------------------------------------------------------------ mesh

    def attach_mesh(self, mesh) -> Mesh:
        """Attaches a mesh (a Mesh, a mesh id, or a path to upload first),
        replacing any; returns its description."""
        mesh_id = self._client._mesh_id(mesh)
        req = meshes_pb2.AttachMeshRequest(document=self.id, mesh=mesh_id)
        result = Mesh.from_proto(self._client._call(self._client._meshes.AttachMesh, req))
        self._info = self.info()
        return result

    def detach_mesh(self) -> None:
        """Detaches the document's mesh."""
        req = meshes_pb2.AttachMeshRequest(document=self.id, mesh="")
        self._client._call(self._client._meshes.AttachMesh, req)
        self._info = self.info()

    def mesh(self) -> Optional[Mesh]:
        """The attached mesh's description, or None."""
        info = self.info()
        if not info.mesh:
            return None
        return self._client.mesh(info.mesh)

    # ------------------------------------------------------------ the document

    def rename(self, name: str) -> DocumentInfo:
        """Renames the document (not a revision)."""
        req = documents_pb2.RenameDocumentRequest(id=self.id, name=name)
        self._info = DocumentInfo.from_proto(
            self._client._call(self._client._documents.RenameDocument, req))
        return self._info

    def share(self, user: str, role: str = "viewer") -> Dict[str, str]:
        """Shares the document with `user` as ``"editor"`` (may edit) or
        ``"viewer"`` (may read, watch, select, comment, review and copy), or
        changes their role (owner only). Returns everyone it is shared with
        after the change, ``{user: role}``. Raises InvalidArgument (a role
        other than those two, a malformed user name), NotFound (UNKNOWN_USER
        on a server with users), PermissionDenied for anyone but the owner."""
        if role not in ("editor", "viewer"):
            raise bad_parameter(
                f"role must be 'editor' or 'viewer', not {role!r} (unshare() revokes)")
        return self._share(user, role)

    def unshare(self, user: str) -> Dict[str, str]:
        """Revokes `user`'s access (owner only); returns the remaining shares."""
        return self._share(user, "")

    def members(self) -> Dict[str, str]:
        """Everyone who may see the document and their role, the owner
        included: ``{"alice": "owner", "bob": "viewer"}``. Only the owner sees
        the others; anyone else sees the owner and themself."""
        d = self._client._call(
            self._client._documents.GetDocument,
            documents_pb2.GetDocumentRequest(id=self.id, view=documents_pb2.BASIC)).document
        out = {d.owner: "owner"} if d.owner else {}
        for sh in d.shares:
            out[sh.user] = sh.role
        if d.role and d.role != "owner" and self._client.user:
            out.setdefault(self._client.user, d.role)
        return out

    def _share(self, user: str, role: str) -> Dict[str, str]:
        if not isinstance(user, str) or not user:
            raise bad_parameter("user must be a non-empty user name")
        req = documents_pb2.ShareDocumentRequest(id=self.id, user=user, role=role)
        r = self._client._call(self._client._documents.ShareDocument, req)
        return {sh.user: sh.role for sh in r.shares}

    def delete(self) -> None:
        """Deletes the document with its history and comments (owner only)."""
        self.close()
        self._client.delete(self.id)


def _comment_id(comment, what: str = "comment") -> str:
    if isinstance(comment, Comment):
        return comment.id
    if not isinstance(comment, str) or not comment:
        raise bad_parameter(f"{what} is a Comment or a comment id, got {comment!r}")
    return comment


class Batch(Operations):
    """Operations collected for one atomic commit (see :meth:`Document.batch`).

    Attributes:
        result: the OpResult once the block has ended (None before, or when
            the batch was empty or discarded).
    """

    def __init__(self, document: Document, options: dict):
        self._doc = document
        self._options = options
        self._commands = []
        self.result: Optional[OpResult] = None

    def __len__(self) -> int:
        return len(self._commands)

    def __enter__(self) -> "Batch":
        stack = getattr(self._doc._batches, "stack", None)
        if stack is None:
            stack = self._doc._batches.stack = []
        stack.append(self)
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        stack = self._doc._batches.stack
        stack.remove(self)
        if exc_type is not None:
            self._commands.clear()
            return False
        if stack:  # nested: the outer batch commits everything
            stack[-1]._commands.extend(self._commands)
            self._commands.clear()
            return False
        if self._commands:
            commands, self._commands = self._commands, []
            self.result = self._doc._apply(commands, self._options)
        return False

    def _submit(self, command, options):
        _check_options(options)  # an unknown parameter is named as such
        if options:
            raise bad_parameter(
                f"inside a batch, pass {', '.join(sorted(options))} to doc.batch(...), "
                "not to one operation")
        self._commands.append(command)
        return None


class Watch:
    """An open change feed (see :meth:`Document.watch`): iterate for events."""

    def __init__(self, call, heartbeats: bool):
        self._call = call
        self._heartbeats = heartbeats
        self._closed = False

    def __iter__(self):
        try:
            for msg in self._call:
                event = event_from_proto(msg)
                if event is None or (event.kind == "heartbeat" and not self._heartbeats):
                    continue
                yield event
        except grpc.RpcError as e:
            if self._closed and e.code() == grpc.StatusCode.CANCELLED:
                return
            raise errors.from_rpc_error(e) from None

    def __enter__(self) -> "Watch":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Ends the feed; an iteration in progress stops."""
        self._closed = True
        self._call.cancel()
