"""Exceptions raised by the SkeletonLab client.

Every refusal of the server arrives as a gRPC status with a canonical code
and, in the standard ``grpc-status-details-bin`` trailer, an ``RpcStatus``
(wire-identical to ``google.rpc.Status``) holding an ``ErrorInfo`` and a
``SkeletonErrorDetail``.  The client raises one exception class per code, all
derived from :class:`Error`, with the details decoded:

========================  =========================================================
exception                 when
========================  =========================================================
``NotFound``              unknown document, node, branch, mesh, comment, revision
``InvalidArgument``       malformed input (parameters, files, NaN coordinates)
``FailedPrecondition``    wrong topology or node kind, would split, no mesh, undo
                          or redo conflict
``Aborted``               stale ``expected_revision``
``PermissionDenied``      the caller may see the document but not do this
``Unauthenticated``       missing or bad token
``ResourceExhausted``     a server limit was exceeded
``Unavailable``           the server is unreachable or shutting down
``Internal``              a bug in the server (it logs it)
``Cancelled``             the call was cancelled (e.g. an interrupted extraction)
``DeadlineExceeded``      the call's timeout passed
``Unimplemented``         the server does not offer this operation
========================  =========================================================

(and ``Unknown``, ``AlreadyExists``, ``OutOfRange``, ``DataLoss`` for the
remaining codes).  Some also derive from the matching built-in exception so
that generic code can catch them: ``InvalidArgument`` is a ``ValueError``,
``NotFound`` a ``LookupError``, ``DeadlineExceeded`` a ``TimeoutError``,
``Unavailable`` a ``ConnectionError`` and ``Unimplemented`` a
``NotImplementedError``.

The client itself raises ``InvalidArgument`` (reason ``BAD_PARAMETER``) for
parameters it can tell are malformed before sending anything, such as an
unknown enum name.
"""

import dataclasses
from typing import List, Optional, Tuple

import grpc

from skeletonlab._proto.v1 import errors_pb2

__all__ = [
    "Conflict", "Error", "Cancelled", "Unknown", "InvalidArgument",
    "DeadlineExceeded", "NotFound", "AlreadyExists", "PermissionDenied",
    "ResourceExhausted", "FailedPrecondition", "Aborted", "OutOfRange",
    "Unimplemented", "Internal", "Unavailable", "DataLoss",
    "Unauthenticated", "from_rpc_error",
]

_DETAILS_KEY = "grpc-status-details-bin"
_ERROR_INFO_URL = "type.googleapis.com/google.rpc.ErrorInfo"
_SKELETON_DETAIL_URL = "type.googleapis.com/skeletonlab.v1.SkeletonErrorDetail"


@dataclasses.dataclass(frozen=True)
class Conflict:
    """One node an undo or redo conflicts on.

    Attributes:
        node: the node id whose values differ from what the step left.
        user: the user who changed it last.
        revision: the revision of that change.
    """

    node: int
    user: str
    revision: int


class Error(Exception):
    """Base class of every error the SkeletonLab client raises.

    Attributes:
        code: the canonical status code's name (``"FAILED_PRECONDITION"``).
        status_code: the same code as a ``grpc.StatusCode``.
        message: the server's message (for people).
        reason: an upper-case token for programs (``"WOULD_SPLIT"``,
            ``"NOT_A_JOINT"``, ``"UNDO_CONFLICT"``, ...); the code's name
            when the server gave none.
        nodes: the offending node ids (a list, possibly empty).
        line: the 1-based line of a bad input file, or ``None``.
        conflicts: for undo and redo conflicts, a list of :class:`Conflict`
            (who changed each offending node last, and at which revision).
        metadata: the ``ErrorInfo`` metadata as a dict of strings.
    """

    #: The grpc.StatusCode this class stands for (None on the base class).
    grpc_code: Optional[grpc.StatusCode] = None

    def __init__(self, message: str, *, code: Optional[str] = None,
                 reason: Optional[str] = None,
                 nodes: Optional[List[int]] = None, line: Optional[int] = None,
                 conflicts: Optional[List[Conflict]] = None,
                 metadata: Optional[dict] = None):
        super().__init__(message)
        status = self.grpc_code or grpc.StatusCode.UNKNOWN
        self.status_code = status
        self.code = code or status.name
        self.message = message
        self.reason = reason or self.code
        self.nodes = list(nodes or [])
        self.line = line
        self.conflicts = list(conflicts or [])
        self.metadata = dict(metadata or {})

    def __str__(self) -> str:
        text = f"{self.code}: {self.message}"
        extras = []
        if self.reason and self.reason != self.code:
            extras.append(self.reason)
        if self.nodes:
            extras.append("nodes " + ",".join(str(n) for n in self.nodes))
        if self.line:
            extras.append(f"line {self.line}")
        return text + (f" [{'; '.join(extras)}]" if extras else "")

    def __repr__(self) -> str:
        return (f"{type(self).__name__}({self.message!r}, reason={self.reason!r}, "
                f"nodes={self.nodes!r}, line={self.line!r})")


def _define(name: str, code: grpc.StatusCode, *bases, doc: str):
    cls = type(name, (Error,) + bases, {"grpc_code": code, "__doc__": doc,
                                         "__module__": __name__})
    return cls


Cancelled = _define("Cancelled", grpc.StatusCode.CANCELLED,
                    doc="The call was cancelled. With progress= and for an extraction "
                        "nothing was committed; a plain call may have completed on the "
                        "server before it heard.")
Unknown = _define("Unknown", grpc.StatusCode.UNKNOWN,
                  doc="An error the server did not classify.")
InvalidArgument = _define(
    "InvalidArgument", grpc.StatusCode.INVALID_ARGUMENT, ValueError,
    doc="Malformed input: parameters, files (with .line), non-finite values.")
DeadlineExceeded = _define(
    "DeadlineExceeded", grpc.StatusCode.DEADLINE_EXCEEDED, TimeoutError,
    doc="The call's deadline passed before the server answered.")
NotFound = _define(
    "NotFound", grpc.StatusCode.NOT_FOUND, LookupError,
    doc="Unknown document, node (in .nodes), branch, mesh, comment or revision.")
AlreadyExists = _define("AlreadyExists", grpc.StatusCode.ALREADY_EXISTS,
                        doc="The resource exists already.")
PermissionDenied = _define(
    "PermissionDenied", grpc.StatusCode.PERMISSION_DENIED,
    doc="The caller may see the document but not do this.")
ResourceExhausted = _define(
    "ResourceExhausted", grpc.StatusCode.RESOURCE_EXHAUSTED,
    doc="A server limit (nodes, batch size, message size, watchers) was exceeded.")
FailedPrecondition = _define(
    "FailedPrecondition", grpc.StatusCode.FAILED_PRECONDITION,
    doc=("Not applicable here: wrong topology or node kind, would split the "
         "skeleton, no mesh attached, or an undo/redo conflict (.conflicts)."))
Aborted = _define("Aborted", grpc.StatusCode.ABORTED,
                  doc="The document is not at the expected revision.")
OutOfRange = _define("OutOfRange", grpc.StatusCode.OUT_OF_RANGE,
                     doc="A value is outside its valid range.")
Unimplemented = _define(
    "Unimplemented", grpc.StatusCode.UNIMPLEMENTED, NotImplementedError,
    doc="The server does not offer this operation (yet).")
Internal = _define("Internal", grpc.StatusCode.INTERNAL,
                   doc="A bug in the server; it has been logged there.")
Unavailable = _define(
    "Unavailable", grpc.StatusCode.UNAVAILABLE, ConnectionError,
    doc="The server cannot be reached or is shutting down.")
DataLoss = _define("DataLoss", grpc.StatusCode.DATA_LOSS,
                   doc="Stored data could not be read.")
Unauthenticated = _define(
    "Unauthenticated", grpc.StatusCode.UNAUTHENTICATED,
    doc="The token is missing or not valid.")

_BY_CODE = {cls.grpc_code: cls for cls in (
    Cancelled, Unknown, InvalidArgument, DeadlineExceeded, NotFound,
    AlreadyExists, PermissionDenied, ResourceExhausted, FailedPrecondition,
    Aborted, OutOfRange, Unimplemented, Internal, Unavailable, DataLoss,
    Unauthenticated)}


def class_for(code: grpc.StatusCode):
    """The exception class for a grpc.StatusCode (Unknown for others)."""
    return _BY_CODE.get(code, Unknown)


def _decode_details(blob: bytes) -> Tuple[Optional[str], List[int],
                                          Optional[int], List[Conflict], dict]:
    reason, nodes, line, conflicts, metadata = None, [], None, [], {}
    status = errors_pb2.RpcStatus()
    try:
        status.ParseFromString(blob)
    except Exception:  # a malformed trailer must not hide the error itself
        return reason, nodes, line, conflicts, metadata
    for any_msg in status.details:
        if any_msg.type_url == _SKELETON_DETAIL_URL:
            detail = errors_pb2.SkeletonErrorDetail()
            if any_msg.Unpack(detail):
                reason = detail.reason or reason
                nodes = list(detail.nodes)
                line = detail.line or None
                conflicts = [Conflict(c.node, c.user, c.revision)
                             for c in detail.conflicts]
        elif any_msg.type_url == _ERROR_INFO_URL:
            info = errors_pb2.ErrorInfo()
            try:
                info.ParseFromString(any_msg.value)
            except Exception:
                continue
            metadata = dict(info.metadata)
            reason = reason or info.reason or None
    if not nodes and metadata.get("nodes"):
        nodes = [int(n) for n in metadata["nodes"].split(",") if n.strip()]
    if line is None and metadata.get("line", "").isdigit():
        line = int(metadata["line"]) or None
    return reason, nodes, line, conflicts, metadata


def from_rpc_error(error: grpc.RpcError) -> Error:
    """Converts a grpc.RpcError into the matching :class:`Error` subclass.

    Reads the canonical code, the message and the details trailer (reason,
    offending nodes, file line, undo conflicts).
    """
    code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
    message = error.details() if hasattr(error, "details") else str(error)
    message = message or (code.name if code else "unknown error")
    trailers = ()
    if hasattr(error, "trailing_metadata"):
        trailers = error.trailing_metadata() or ()
    reason, nodes, line, conflicts, metadata = None, [], None, [], {}
    for key, value in trailers:
        if key == _DETAILS_KEY and isinstance(value, bytes):
            reason, nodes, line, conflicts, metadata = _decode_details(value)
    cls = class_for(code)
    return cls(message, reason=reason, nodes=nodes, line=line,
               conflicts=conflicts, metadata=metadata)


def bad_parameter(message: str) -> InvalidArgument:
    """The client-side refusal of a malformed parameter (nothing was sent)."""
    return InvalidArgument(message, reason="BAD_PARAMETER")
