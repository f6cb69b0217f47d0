"""SkeletonLab: a Python client for the skeletonlab-server editing service.

    import skeletonlab

    client = skeletonlab.connect()                  # $SKELETONLAB_SERVER or 127.0.0.1:50051
    doc = client.import_file("dino.skel")
    doc.remove_spurious()
    doc.resample(all=True, count=8)
    print(doc.revision, len(doc.nodes), len(doc.links))
    doc.export("dino-clean.skel")

A :class:`Document` keeps a replica of the skeleton (``doc.nodes``,
``doc.links``, and as NumPy arrays ``doc.positions``, ``doc.radii``,
``doc.node_ids``, ``doc.link_array`` when NumPy is installed) current through
the server's change feed; every operation is a method returning an
:class:`OpResult`; ``doc.to_swc()`` and ``client.from_swc(text)`` go to and
from SWC text; refusals raise exceptions named after the gRPC status code
(``skeletonlab.FailedPrecondition``, ...) carrying the reason, the offending
nodes, the file line and undo conflicts.
"""

from skeletonlab.client import DEFAULT_ADDRESS, Client, connect
from skeletonlab.document import Batch, Document, Watch
from skeletonlab.errors import (Aborted, AlreadyExists, Cancelled, Conflict, DataLoss,
                                DeadlineExceeded, Error, FailedPrecondition, Internal,
                                InvalidArgument, NotFound, OutOfRange, PermissionDenied,
                                ResourceExhausted, Unauthenticated, Unavailable,
                                Unimplemented, Unknown)
from skeletonlab.model import (FORMATS, NODE_TYPES, AxisAngle, ChangeEvent, CheckReport, Comment,
                               CommentEvent, Delta, DocumentInfo, ExportReport,
                               HeartbeatEvent, ImportRepair, ImportReport, Kinds, LinkSet,
                               Mesh, MeshData, Node, OpResult, Presence, PresenceEvent,
                               Progress, Quaternion, Report, RestoreResult, Revision,
                               NextUnreviewed, ReviewCoverage, ReviewEvent, ReviewStatus,
                               Selection, SkeletonState, SnapshotEvent, StaleReviews,
                               UndoResult, Vec3)

__version__ = "0.1.0"

__all__ = [
    "connect", "Client", "Document", "Batch", "Watch", "DEFAULT_ADDRESS", "FORMATS",
    "NODE_TYPES",
    # values
    "Vec3", "Node", "AxisAngle", "Quaternion", "Delta", "Report", "OpResult",
    "UndoResult", "RestoreResult", "Kinds", "DocumentInfo", "ImportRepair",
    "ImportReport", "ExportReport", "Mesh", "MeshData", "CheckReport", "Selection",
    "Presence", "Comment", "Revision", "Progress", "SkeletonState", "LinkSet",
    "SnapshotEvent", "ChangeEvent", "PresenceEvent", "CommentEvent", "HeartbeatEvent",
    "ReviewEvent", "ReviewStatus", "ReviewCoverage", "StaleReviews", "NextUnreviewed",
    # errors
    "Error", "Conflict", "Cancelled", "Unknown", "InvalidArgument", "DeadlineExceeded",
    "NotFound", "AlreadyExists", "PermissionDenied", "ResourceExhausted",
    "FailedPrecondition", "Aborted", "OutOfRange", "Unimplemented", "Internal",
    "Unavailable", "DataLoss", "Unauthenticated",
]
