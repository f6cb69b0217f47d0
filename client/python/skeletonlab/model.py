"""Plain Python values for what the server sends and takes.

Nodes, links, deltas, reports, comments, revisions, meshes and watch events
as immutable named tuples and data classes, with the conversions from and to
the generated protobuf messages (which stay private to the package).

Units: positions and radii are in model units (the unit of the imported file
or mesh), angles in radians, times in milliseconds since the Unix epoch (UTC)
in fields named ``*_ms``.  Node ids are ints; a link or a branch reference is
a tuple ``(a, b)`` with ``a < b``.
"""

import collections.abc
import dataclasses
import datetime
import functools
import math
import os
import types as _types
from typing import (Dict, Iterable, List, Mapping, NamedTuple, Optional,
                    Sequence, Tuple, Union)

from skeletonlab import catalog
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab._proto.v1 import types_pb2
from skeletonlab.errors import bad_parameter

__all__ = [
    "Vec3", "Node", "AxisAngle", "Quaternion", "Delta", "Report", "OpResult",
    "UndoResult", "RestoreResult", "Kinds", "DocumentInfo", "ImportRepair",
    "ImportReport", "ExportReport", "Mesh", "MeshData", "CheckReport",
    "Selection", "Presence", "Comment", "Revision", "Progress",
    "SkeletonState", "LinkSet", "SnapshotEvent", "ChangeEvent",
    "PresenceEvent", "CommentEvent", "HeartbeatEvent", "FORMATS", "NODE_TYPES",
    "ReviewCoverage", "StaleReviews", "ReviewStatus", "NextUnreviewed", "ReviewEvent",
]

Link = Tuple[int, int]


class Vec3(NamedTuple):
    """A point or direction in model space."""

    x: float
    y: float
    z: float


#: The node kinds by degree (number of links): see :attr:`Node.kind`.
_KIND_BY_DEGREE = ("isolated", "leaf", "joint")


class Node(NamedTuple):
    """A skeleton node: stable id, position, ball radius (>= 0), the
    articulation flag (only ever set on joints) and its annotations.

    Attributes:
        type: the SWC structure type, an int (0 undefined, 1 soma, 2 axon,
            3 basal dendrite, 4 apical dendrite, 5 fork point, 6 end point,
            7 and up custom; :attr:`type_name` gives the name).
        tags: the node's tags, a tuple of str, sorted and unique as the
            server keeps them (``"ends" in node.tags``).
        locked: explicit edits that would move, resize or remove the node are
            refused (FailedPrecondition, reason NODE_LOCKED); automatic
            operations leave it as it is.
        degree: the number of links at the node in the skeleton it was read
            with (``doc.nodes``, ``doc.snapshot()``, ``doc.skeleton()``, a
            snapshot event), kept current by the replica as links come and
            go; None where no skeleton is at hand (the nodes of a Delta, a
            Node made by hand).

    ``degree`` is derived, not a value of the node: it takes no part in
    ``==`` and ``hash`` (a Node made by hand equals the replica's node with
    the same values).
    """

    id: int
    position: Vec3
    radius: float
    articulation: bool = False
    type: int = 0
    tags: Tuple[str, ...] = ()
    locked: bool = False
    degree: Optional[int] = None

    @property
    def kind(self) -> Optional[str]:
        """The node's kind by its degree, as the server's selections and
        counts name it: "isolated" (no link), "leaf" (one), "joint" (two;
        an articulation is a joint with its flag set) or "branching" (three
        or more). None when the degree is not known (see ``degree``)."""
        d = self.degree
        if d is None:
            return None
        return _KIND_BY_DEGREE[d] if d < len(_KIND_BY_DEGREE) else "branching"

    @property
    def type_name(self) -> str:
        """The name of the node's SWC type ("soma", "basal_dendrite"; the
        names of NodeType), "" for a custom type (7 and up)."""
        return _NODE_TYPE_NAMES.get(self.type, "")

    def _values(self):
        return tuple.__getitem__(self, slice(0, 7))

    def __eq__(self, other):
        if isinstance(other, Node):
            return self._values() == other._values()
        return tuple.__eq__(self, other)

    def __ne__(self, other):
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    def __hash__(self):
        return hash(self._values())


class AxisAngle(NamedTuple):
    """A rotation by ``angle`` radians (counter-clockwise) about ``axis``
    (any non-zero length)."""

    axis: Tuple[float, float, float]
    angle: float


class Quaternion(NamedTuple):
    """A rotation as a unit quaternion (w, x, y, z)."""

    w: float
    x: float
    y: float
    z: float


def _time(ms: int) -> datetime.datetime:
    return datetime.datetime.fromtimestamp(ms / 1000.0, tz=datetime.timezone.utc)


# ---------------------------------------------------------------- conversions

def vec3_from_proto(v) -> Vec3:
    """A Vec3 from a types_pb2.Vec3."""
    return Vec3(v.x, v.y, v.z)


def vec3_to_proto(value, out=None, what="a vector"):
    """Fills (or makes) a types_pb2.Vec3 from any 3-sequence of numbers."""
    try:
        x, y, z = (float(c) for c in value)
    except (TypeError, ValueError):
        raise bad_parameter(f"{what} needs 3 numbers (x, y, z), got {value!r}") from None
    out = out if out is not None else types_pb2.Vec3()
    out.x, out.y, out.z = x, y, z
    return out


def node_from_proto(n, degree: Optional[int] = None) -> Node:
    """A Node from a types_pb2.Node (with its degree when known)."""
    return Node(n.id, Vec3(n.position.x, n.position.y, n.position.z), n.radius,
                n.articulation, n.type, tuple(n.tags), n.locked, degree)


def node_to_proto(node, out) -> None:
    """Fills a types_pb2.Node from a Node, a tuple (id, position, radius
    [, articulation[, type[, tags[, locked]]]]) or a mapping with those keys
    (a type is a number or a name such as "soma"; tags are a list of str)."""
    if isinstance(node, Mapping):
        node = Node(node["id"], node["position"], node.get("radius", 0.0),
                    node.get("articulation", False), node.get("type", 0),
                    node.get("tags", ()), node.get("locked", False))
    try:
        nid, position, radius, *rest = node
    except (TypeError, ValueError):
        raise bad_parameter(
            f"a node is (id, (x, y, z), radius[, articulation[, type[, tags[, locked]]]]), "
            f"got {node!r}") from None
    out.id = _node_id(nid)
    vec3_to_proto(position, out.position, "a node position")
    out.radius = float(radius)
    out.articulation = bool(rest[0]) if rest else False
    if len(rest) > 1:
        out.type = node_type(rest[1], "a node's type")
    if len(rest) > 2:
        tags = rest[2]
        if isinstance(tags, str) or not isinstance(tags, collections.abc.Iterable):
            raise bad_parameter(f"a node's tags are a list of str, got {tags!r}")
        tags = list(tags)
        if not all(isinstance(t, str) for t in tags):
            raise bad_parameter(f"a node's tags are a list of str, got {tags!r}")
        out.tags.extend(sorted(set(tags)))
    if len(rest) > 3:
        out.locked = bool(rest[3])


def _node_id(value) -> int:
    """An int node id from an int-like value (ints, numpy integers)."""
    if isinstance(value, (bool, str, bytes, float)):
        raise bad_parameter(f"a node id is a non-negative integer, got {value!r}")
    try:
        as_int = int(value)
    except (TypeError, ValueError):
        raise bad_parameter(f"a node id is a non-negative integer, got {value!r}") from None
    if as_int != value or as_int < 0:
        raise bad_parameter(f"a node id is a non-negative integer, got {value!r}")
    return as_int


def node_id(value) -> int:
    """Checks and returns one node id."""
    return _node_id(value)


def node_ids(values, what="nodes") -> List[int]:
    """A list of node ids from an int or an iterable of ints."""
    if values is None:
        return []
    if isinstance(values, (str, bytes)):
        raise bad_parameter(f"{what} is a list of node ids, got {values!r}")
    if not isinstance(values, collections.abc.Iterable):
        values = [values]
    return [_node_id(v) for v in values]


def link_of(value, what="a branch") -> Link:
    """Normalizes a link or branch reference: (a, b), [a, b] or "a-b"."""
    if isinstance(value, str):
        parts = value.replace(" ", "").split("-")
        if len(parts) != 2 or not all(p.isdigit() for p in parts):
            raise bad_parameter(f"{what} is written A-B, got {value!r}")
        value = [int(p) for p in parts]
    try:
        a, b = value
    except (TypeError, ValueError):
        raise bad_parameter(f"{what} is a pair of node ids (a, b), got {value!r}") from None
    a, b = _node_id(a), _node_id(b)
    return (a, b) if a <= b else (b, a)


def link_to_proto(value, out, what="a branch") -> None:
    out.a, out.b = link_of(value, what)


def link_from_proto(link) -> Link:
    """A link (a, b), a <= b, from a types_pb2.Link."""
    return (link.a, link.b) if link.a <= link.b else (link.b, link.a)


def rotation_to_proto(value, out) -> None:
    """Fills a types_pb2.Rotation from an AxisAngle, a Quaternion, a pair
    (axis, angle), a 4-sequence (w, x, y, z) or a mapping
    {"axis": ..., "angle": ...} / {"quaternion": (w, x, y, z)}."""
    if isinstance(value, Mapping):
        if "quaternion" in value:
            value = Quaternion(*value["quaternion"])
        elif "axis" in value:
            value = AxisAngle(value["axis"], value.get("angle", 0.0))
        else:
            raise bad_parameter(f"a rotation needs 'axis' and 'angle' or 'quaternion', got {value!r}")
    if isinstance(value, Quaternion):
        q = out.quaternion
        q.w, q.x, q.y, q.z = (float(c) for c in value)
        return
    if isinstance(value, Sequence) and len(value) == 2:
        axis, angle = value
        vec3_to_proto(axis, out.axis_angle.axis, "a rotation axis")
        try:
            out.axis_angle.angle = float(angle)
        except (TypeError, ValueError):
            raise bad_parameter(f"a rotation angle is a number (radians), got {angle!r}") from None
        return
    if isinstance(value, Sequence) and len(value) == 4:
        q = out.quaternion
        try:
            q.w, q.x, q.y, q.z = (float(c) for c in value)
        except (TypeError, ValueError):
            raise bad_parameter(f"a quaternion is 4 numbers (w, x, y, z), got {value!r}") from None
        return
    raise bad_parameter(
        f"a rotation is (axis, angle), (w, x, y, z), AxisAngle or Quaternion, got {value!r}")


def enum_value(enum_wrapper, name, what: str, default=None) -> int:
    """An enum number from a case-insensitive name ("transfer",
    "MERGE_MIDPOINT", "merge-midpoint"; "leaf" for NODE_KIND_LEAF) or the
    number itself. `enum_wrapper` is a generated enum or its EnumDescriptor;
    the names are the descriptor's (see :func:`skeletonlab.catalog.enum_names`)."""
    descriptor = getattr(enum_wrapper, "DESCRIPTOR", enum_wrapper)
    if name is None:
        return default if default is not None else 0
    if isinstance(name, int) and not isinstance(name, bool):
        if name in descriptor.values_by_number:
            return name
    elif isinstance(name, str):
        number = catalog.enum_number(descriptor, name)
        if number is not None:
            return number
    choices = ", ".join(catalog.enum_names(descriptor))
    raise bad_parameter(f"{what} is one of {choices}; got {name!r}")


def named_number(enum, value, what: str) -> int:
    """A number whose values have names (``ParamInfo.value_names``, such as
    the SWC node types of NodeType): an int (0 to 2**32 - 1, named or not),
    or a value's name, case-insensitive, with "_", "-" or " " between words
    ("soma", "basal_dendrite", "Basal-Dendrite"). 0's name counts too
    ("undefined")."""
    names = catalog.named_numbers(enum)
    if isinstance(value, str):
        key = value.strip().lower().replace("-", "_").replace(" ", "_")
        if key in names:
            return names[key]
    elif not isinstance(value, (bool, bytes, float)):
        try:
            number = int(value)
        except (TypeError, ValueError):
            number = None
        if number is not None and number == value and 0 <= number < 2 ** 32:
            return number
    choices = ", ".join(f"{name!r} ({number})" for name, number in names.items())
    raise bad_parameter(f"{what} is a non-negative integer or one of {choices}; got {value!r}")


def node_type(value, what: str = "type") -> int:
    """An SWC node type number from a number or a NodeType name ("soma")."""
    return named_number(types_pb2.NodeType, value, what)


#: The named SWC node types (NodeType): {"undefined": 0, "soma": 1, ...};
#: 7 and up are custom and have no name.
NODE_TYPES = catalog.node_types()
_NODE_TYPE_NAMES = {number: name for name, number in NODE_TYPES.items()}


def type_set(value, what: str = "protect_types") -> List[int]:
    """The node types of a TypeSet parameter (``protect_types``): a list or
    tuple of numbers or names, one number or name alone, or "none" (the
    empty set)."""
    if isinstance(value, str):
        return [] if value.strip().lower() == "none" else [node_type(value, what)]
    if isinstance(value, collections.abc.Iterable) and not isinstance(value, (bytes, Mapping)):
        return [node_type(v, f"an item of {what}") for v in value]
    return [node_type(value, what)]


# ---------------------------------------------------------------- formats

#: Skeleton file formats by name, in the order of the API's SkeletonFormat
#: (names and file endings come from its FormatInfo options).
FORMATS = {f.name: f.number for f in catalog.formats()}
_FORMAT_NAMES = {v: k for k, v in FORMATS.items()}


def read_revision(revision) -> dict:
    """The keyword arguments that set a read request's revision: none for the
    current revision (None), else ``{"revision": R}`` (0 is the creation
    revision)."""
    if revision is None:
        return {}
    if isinstance(revision, bool) or not isinstance(revision, int) or revision < 0:
        raise bad_parameter(f"a revision is a non-negative integer, got {revision!r}")
    return {"revision": revision}


def format_value(name, path: Optional[str] = None, required: bool = False) -> int:
    """The SkeletonFormat number for a format name, or (name None) for a file
    name's extension. 0 (unspecified: the server detects it) when neither
    says, unless `required`."""
    if name is not None:
        key = str(name).lower().lstrip(".")
        if key in FORMATS:
            return FORMATS[key]
        raise bad_parameter(f"unknown skeleton format {name!r}; one of {', '.join(FORMATS)}")
    if path is not None:
        found = catalog.format_from_path(os.path.basename(str(path)))
        if found is not None:
            return found.number
    if required:
        raise bad_parameter(
            f"the extension of {path!r} names no skeleton format; give format= "
            f"(one of {', '.join(FORMATS)})")
    return documents_pb2.SKELETON_FORMAT_UNSPECIFIED


def format_name(value: int) -> str:
    """The lower-case format name of a SkeletonFormat number ("" if unset)."""
    return _FORMAT_NAMES.get(value, "")


# ---------------------------------------------------------------- results

class Delta:
    """The effect of one revision: the resulting values of every added,
    removed and changed node and link. Converted from the server's message
    on first access (large deltas cost nothing until read).

    Attributes:
        added_nodes: list of Node.
        removed_nodes: list of Node (their values before removal).
        changed_nodes: list of (before, after) Node pairs.
        added_links, removed_links: lists of (a, b) with a < b.
        next_id: the document's next node id after the delta (0 = unchanged).
    """

    __slots__ = ("_proto", "_cache")

    def __init__(self, proto=None):
        self._proto = proto if proto is not None else types_pb2.Delta()
        self._cache = {}

    @classmethod
    def from_proto(cls, d) -> "Delta":
        """Converts the API message (private to the package)."""
        return cls(d)

    def _get(self, name, make):
        value = self._cache.get(name)
        if value is None:
            value = self._cache[name] = make()
        return value

    @property
    def added_nodes(self) -> List[Node]:
        """The added nodes (list of Node)."""
        return self._get("an", lambda: [node_from_proto(n) for n in self._proto.added_nodes])

    @property
    def removed_nodes(self) -> List[Node]:
        """The removed nodes, with their values before removal."""
        return self._get("rn", lambda: [node_from_proto(n) for n in self._proto.removed_nodes])

    @property
    def changed_nodes(self) -> List[Tuple[Node, Node]]:
        """The changed nodes as (before, after) pairs."""
        return self._get("cn", lambda: [(node_from_proto(c.before), node_from_proto(c.after))
                                        for c in self._proto.changed_nodes])

    @property
    def added_links(self) -> List[Link]:
        """The added links (a, b), a < b."""
        return self._get("al", lambda: [link_from_proto(l) for l in self._proto.added_links])

    @property
    def removed_links(self) -> List[Link]:
        """The removed links (a, b), a < b."""
        return self._get("rl", lambda: [link_from_proto(l) for l in self._proto.removed_links])

    @property
    def next_id(self) -> int:
        """The next node id after the delta (0 = unchanged)."""
        return self._proto.next_id

    @property
    def added(self) -> List[int]:
        """Ids of the added nodes."""
        return [n.id for n in self._proto.added_nodes]

    @property
    def removed(self) -> List[int]:
        """Ids of the removed nodes."""
        return [n.id for n in self._proto.removed_nodes]

    @property
    def changed(self) -> List[int]:
        """Ids of the changed nodes."""
        return [c.after.id for c in self._proto.changed_nodes]

    @property
    def empty(self) -> bool:
        """True when the delta changes nothing."""
        p = self._proto
        return not (p.added_nodes or p.removed_nodes or p.changed_nodes or p.added_links
                    or p.removed_links)

    def __eq__(self, other) -> bool:
        if not isinstance(other, Delta):
            return NotImplemented
        return self._proto == other._proto

    def __repr__(self) -> str:
        p = self._proto
        return (f"Delta(+{len(p.added_nodes)} -{len(p.removed_nodes)} ~{len(p.changed_nodes)} "
                f"nodes, +{len(p.added_links)} -{len(p.removed_links)} links)")


@dataclasses.dataclass(frozen=True)
class Report:
    """What an operation reports besides its delta.

    Attributes:
        op: the operation's name ("remove-spurious").
        summary: one line for people.
        nodes: node ids the report is about (e.g. nodes recenter left alone).
        branches: branch references the report is about (removed branches).
        values: named figures ({"removed_branches": 3.0}).
        kept: ids of the nodes the operation left as they are because they
            are locked or of a protected type (``protect_types``) where it
            would have changed them.
    """

    op: str
    summary: str
    nodes: List[int]
    branches: List[Link]
    values: Dict[str, float]
    kept: List[int] = dataclasses.field(default_factory=list)

    @classmethod
    def from_proto(cls, r) -> "Report":
        """Converts the API message (private to the package)."""
        return cls(r.op, r.summary, list(r.nodes), [link_from_proto(l) for l in r.branches],
                   {v.name: v.value for v in r.values}, list(r.kept))


@dataclasses.dataclass(frozen=True)
class OpResult:
    """The result of an operation or a batch.

    Attributes:
        revision: the new revision (the current one when nothing was
            committed).
        committed: False for validate_only and for an empty delta.
        delta: the (composed) Delta.
        reports: one Report per command, in order.
        would_be_revision: with validate_only, the revision that committing
            the same operations now would make (``revision + 1``), or 0 when
            their delta is empty and they would make none; 0 for a call
            without validate_only.
    """

    revision: int
    committed: bool
    delta: Delta
    reports: List[Report]
    would_be_revision: int = 0

    @property
    def report(self) -> Optional[Report]:
        """The report of the last (for a single operation: the) command."""
        return self.reports[-1] if self.reports else None

    @property
    def added(self) -> List[int]:
        """Ids of the nodes the operation added."""
        return self.delta.added

    @property
    def removed(self) -> List[int]:
        """Ids of the nodes the operation removed."""
        return self.delta.removed

    @property
    def kept(self) -> List[int]:
        """Ids of the nodes the operations kept as they were because they are
        locked or of a protected type (every report's ``kept``, each id once,
        in order)."""
        seen = {}
        for r in self.reports:
            for nid in r.kept:
                seen.setdefault(nid, None)
        return list(seen)

    @property
    def changed(self) -> List[int]:
        """Ids of the nodes the operation changed."""
        return self.delta.changed

    @classmethod
    def from_proto(cls, r) -> "OpResult":
        """Converts the API message (private to the package)."""
        return cls(r.revision, r.committed, Delta.from_proto(r.delta),
                   [Report.from_proto(x) for x in r.reports], r.would_be_revision)


@dataclasses.dataclass(frozen=True)
class UndoResult:
    """The result of an undo or redo.

    Attributes:
        revision: the new revision.
        delta: the inverse (undo) or re-applied (redo) effect.
        step_revision: the revision whose step was undone or redone.
        op: the step's operation name.
    """

    revision: int
    delta: Delta
    step_revision: int
    op: str

    @classmethod
    def from_proto(cls, r) -> "UndoResult":
        """Converts the API message (private to the package)."""
        return cls(r.revision, Delta.from_proto(r.delta), r.step_revision, r.op)


@dataclasses.dataclass(frozen=True)
class RestoreResult:
    """The result of restoring a past revision: the new revision and its delta."""

    revision: int
    delta: Delta


@dataclasses.dataclass(frozen=True)
class Kinds:
    """Node counts per kind (articulations are joints too)."""

    leaf: int = 0
    joint: int = 0
    branching: int = 0
    articulation: int = 0
    isolated: int = 0

    @classmethod
    def from_proto(cls, k) -> "Kinds":
        """Converts the API message (private to the package)."""
        return cls(k.leaf, k.joint, k.branching, k.articulation, k.isolated)


@dataclasses.dataclass(frozen=True)
class DocumentInfo:
    """A document's metadata at one revision (counts, mesh, owner, role).

    ``types`` (SWC type number -> nodes), ``tags`` (tag -> nodes) and
    ``locked`` (nodes) count only what is present; they are filled where the
    server has the skeleton loaded (Document.info always; Client.documents()
    for the documents in its memory) and empty otherwise. ``tags`` holds the
    256 most used tags; ``distinct_tags`` says how many there are.
    """

    id: str
    name: str
    revision: int
    nodes: int
    links: int
    components: int
    branches: int
    loops: int
    kinds: Kinds
    mesh: Optional[str]
    owner: str
    role: str
    create_time_ms: int
    update_time_ms: int
    types: Dict[int, int] = dataclasses.field(default_factory=dict)
    tags: Dict[str, int] = dataclasses.field(default_factory=dict)
    locked: int = 0
    distinct_tags: int = 0

    @classmethod
    def from_proto(cls, d) -> "DocumentInfo":
        """Converts the API message (private to the package)."""
        return cls(d.id, d.name, d.revision, d.nodes, d.links, d.components, d.branches,
                   d.loops, Kinds.from_proto(d.kinds), d.mesh or None, d.owner, d.role,
                   d.create_time_ms, d.update_time_ms,
                   {t: n for t, n in sorted(d.types.items()) if n},
                   {t: n for t, n in sorted(d.tags.items()) if n}, d.locked,
                   d.distinct_tags)


@dataclasses.dataclass(frozen=True)
class ImportRepair:
    """One repair or drop an import made (kind is a token such as
    "DUPLICATE_LINK"; lines are some of the 1-based lines concerned)."""

    kind: str
    count: int
    message: str
    lines: List[int]


@dataclasses.dataclass(frozen=True)
class ImportReport:
    """What an import (or extraction) read: format, counts, repairs."""

    format: str
    nodes: int
    links: int
    components: int
    repairs: List[ImportRepair]

    @classmethod
    def from_proto(cls, r) -> "ImportReport":
        """Converts the API message (private to the package)."""
        return cls(format_name(r.format), r.nodes, r.links, r.components,
                   [ImportRepair(x.kind, x.count, x.message, list(x.lines)) for x in r.repairs])


@dataclasses.dataclass(frozen=True)
class ExportReport:
    """What an export wrote.

    Attributes:
        path: the file written (None for export_bytes).
        format: the format's name.
        nodes, links: counts written.
        lost: what the format cannot hold ("radii", "articulation flags", ...).
        revision: the revision exported.
        size: bytes written.
    """

    path: Optional[str]
    format: str
    nodes: int
    links: int
    lost: List[str]
    revision: int
    size: int


@dataclasses.dataclass(frozen=True)
class Mesh:
    """A stored mesh's description (id = content hash, stable)."""

    id: str
    name: str
    vertices: int
    faces: int
    components: int
    closed: bool
    manifold: bool
    bounds_min: Vec3
    bounds_max: Vec3

    @classmethod
    def from_proto(cls, m) -> "Mesh":
        """Converts the API message (private to the package)."""
        return cls(m.id, m.name, m.vertices, m.faces, m.components, m.closed, m.manifold,
                   vec3_from_proto(m.bounds_min), vec3_from_proto(m.bounds_max))


@dataclasses.dataclass(frozen=True)
class MeshData:
    """A mesh's arrays: vertices as (x, y, z) and faces as vertex index triples."""

    mesh: Mesh
    vertices: List[Tuple[float, float, float]]
    faces: List[Tuple[int, int, int]]


#: What a check says instead of counting nodes outside an open mesh.
OPEN_MESH_NOTE = "the mesh is open: inside/outside is not defined"


@dataclasses.dataclass(frozen=True, repr=False)
class CheckReport:
    """The quality report of a document; field names as in the API.

    The mesh: ``mesh_attached`` says whether the document has a mesh, open
    or closed, and ``mesh_closed`` whether it is closed (watertight);
    ``has_mesh`` is both at once. Inside and outside are defined for a
    closed mesh only: ``nodes_outside`` and ``outside_nodes`` are computed
    only when has_mesh is true, and are 0 and [] otherwise, which does not
    mean that every node is inside (``str(report)`` and ``repr(report)`` say
    "the mesh is open: inside/outside is not defined"). The distances to the
    surface and the centeredness are computed with any mesh.

    ``surface_distance_mean`` and ``surface_distance_max`` are the mean and
    the largest distance from a node's centre to the nearest point of the
    mesh surface (model units), ``farthest_from_surface`` the node where it
    is largest; -1, -1 and 0 without a mesh or without nodes.

    ``centeredness`` is the mean, over the ``centeredness_nodes`` joints and
    leaves whose plane cuts a closed section of the mesh, of the node's
    distance from the section's area centroid divided by the section's
    equivalent radius (0 perfectly centred, 1 at the surface of a round
    tube); ``max_centeredness`` is the largest value. Both are -1 without a
    mesh or when no section closes.

    ``typed`` says whether any node has an SWC type; ``somas`` lists the
    somas (connected groups of type-1 nodes, each by its node of largest
    radius); a typed skeleton's components without a soma and with several
    are listed in ``components_without_soma`` and
    ``components_with_several_somas`` (each by its smallest node id).
    """

    revision: int
    nodes: int
    links: int
    kinds: Kinds
    leaf_ending_branches: int
    internal_branches: int
    looping_branches: int
    ring_branches: int
    components: int
    loops: int
    has_mesh: bool
    nodes_outside: int
    outside_nodes: List[int]
    spurious_candidates: int
    spurious_branches: List[Link]
    intersecting_leaf_balls: int
    intersecting_leaves: List[int]
    zero_radii: int
    non_finite_radii: int
    duplicate_positions: int
    total_length: float
    centeredness: float
    typed: bool = False
    somas: List[int] = dataclasses.field(default_factory=list)
    components_without_soma: List[int] = dataclasses.field(default_factory=list)
    components_with_several_somas: List[int] = dataclasses.field(default_factory=list)
    mesh_attached: bool = False
    mesh_closed: bool = False
    surface_distance_mean: float = -1.0
    surface_distance_max: float = -1.0
    farthest_from_surface: int = 0
    centeredness_nodes: int = 0
    max_centeredness: float = -1.0

    @classmethod
    def from_proto(cls, r) -> "CheckReport":
        """Converts the API message (private to the package)."""
        return cls(r.revision, r.nodes, r.links, Kinds.from_proto(r.kinds),
                   r.leaf_ending_branches, r.internal_branches, r.looping_branches,
                   r.ring_branches, r.components, r.loops, r.has_mesh, r.nodes_outside,
                   list(r.outside_nodes), r.spurious_candidates,
                   [link_from_proto(l) for l in r.spurious_branches],
                   r.intersecting_leaf_balls, list(r.intersecting_leaves), r.zero_radii,
                   r.non_finite_radii, r.duplicate_positions, r.total_length, r.centeredness,
                   r.typed, list(r.somas), list(r.components_without_soma),
                   list(r.components_with_several_somas),
                   # has_mesh (a closed mesh) implies both, from any server.
                   r.mesh_attached or r.has_mesh, r.mesh_closed or r.has_mesh,
                   r.surface_distance_mean, r.surface_distance_max,
                   r.farthest_from_surface, r.centeredness_nodes, r.max_centeredness)

    def to_dict(self) -> dict:
        """The report as plain JSON-ready values."""
        return dataclasses.asdict(self)

    @property
    def mesh_state(self) -> str:
        """"none", "closed" or "open" (an open or non-manifold mesh)."""
        if not self.mesh_attached:
            return "none"
        return "closed" if self.mesh_closed else "open"

    def _outside(self) -> str:
        if self.has_mesh:
            listed = _id_list(self.outside_nodes)
            return f"{self.nodes_outside}" + (f" ({listed})" if listed else "")
        return f"- ({OPEN_MESH_NOTE})" if self.mesh_attached else "- (no mesh)"

    def _surface(self) -> str:
        if self.surface_distance_max < 0:
            return "- (no mesh)"
        return (f"mean {self.surface_distance_mean:.6g}, largest "
                f"{self.surface_distance_max:.6g} (node {self.farthest_from_surface})")

    def _centeredness(self) -> str:
        if self.centeredness >= 0:
            nodes = self.centeredness_nodes
            return (f"{self.centeredness:.6g} (largest {self.max_centeredness:.6g}, over "
                    f"{_count(nodes, 'node')})")
        return ("- (no section of the mesh closes around a node)" if self.mesh_attached
                else "- (no mesh)")

    def __str__(self) -> str:
        k = self.kinds
        spurious = ", ".join(f"{a}-{b}" for a, b in self.spurious_branches[:10])
        if len(self.spurious_branches) > 10:
            spurious += ", ..."
        leaves = _id_list(self.intersecting_leaves)

        def finding(ids):
            if not self.typed:
                return "- (untyped)"
            listed = _id_list(ids)
            return f"{len(ids)}" + (f" ({listed})" if listed else "")

        mesh = {"none": "none", "closed": "closed",
                "open": "open: inside/outside is not defined"}[self.mesh_state]
        rows = [
            ("revision", self.revision), ("nodes", self.nodes), ("links", self.links),
            ("leaves", k.leaf), ("joints", k.joint), ("branching nodes", k.branching),
            ("articulations", k.articulation), ("isolated nodes", k.isolated),
            ("leaf-ending branches", self.leaf_ending_branches),
            ("internal branches", self.internal_branches),
            ("looping branches", self.looping_branches), ("rings", self.ring_branches),
            ("components", self.components), ("loops", self.loops),
            ("mesh", mesh),
            ("nodes outside the mesh", self._outside()),
            ("distance to the surface", self._surface()),
            ("spurious candidates",
             f"{self.spurious_candidates}" + (f" ({spurious})" if spurious else "")),
            ("intersecting leaf balls",
             f"{self.intersecting_leaf_balls}" + (f" ({leaves})" if leaves else "")),
            ("zero radii", self.zero_radii), ("non-finite radii", self.non_finite_radii),
            ("duplicate positions", self.duplicate_positions),
            ("total length", f"{self.total_length:.6g}"),
            ("centeredness", self._centeredness()),
            ("typed", "yes" if self.typed else "no (no node has an SWC type)"),
            ("somas", f"{len(self.somas)}" + (f" ({_id_list(self.somas)})" if self.somas else "")),
            ("components without soma", finding(self.components_without_soma)),
            ("components with several somas", finding(self.components_with_several_somas)),
        ]
        width = max(len(name) for name, _ in rows)
        return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)

    def __repr__(self) -> str:
        parts = [f"revision {self.revision}: {_count(self.nodes, 'node')}, "
                 f"{_count(self.links, 'link')}, {_count(self.components, 'component')}, "
                 f"{_count(self.loops, 'loop')}"]
        if self.mesh_state == "none":
            parts.append("no mesh")
        elif self.mesh_state == "open":
            parts.append(OPEN_MESH_NOTE)
        else:
            parts.append(f"closed mesh, {_count(self.nodes_outside, 'node')} outside")
        if self.surface_distance_max >= 0:
            parts.append(f"surface distance mean {self.surface_distance_mean:.6g}, largest "
                         f"{self.surface_distance_max:.6g} at node {self.farthest_from_surface}")
        if self.centeredness >= 0:
            parts.append(f"centeredness {self.centeredness:.6g} over "
                         f"{_count(self.centeredness_nodes, 'node')}")
        parts.append(f"{_count(self.spurious_candidates, 'spurious candidate')}")
        return f"<CheckReport {'; '.join(parts)}>"


def _count(n: int, word: str) -> str:
    """"1 node", "3 nodes"."""
    return f"{n} {word}{'' if n == 1 else 's'}"


def _id_list(ids, limit: int = 10) -> str:
    """At most `limit` ids joined by ", " (then "...")."""
    text = ", ".join(str(i) for i in ids[:limit])
    return text + (", ..." if len(ids) > limit else "")


@dataclasses.dataclass(frozen=True)
class Selection:
    """A user's selection on a document: node ids and branch references."""

    user: str
    nodes: List[int]
    branches: List[Link]

    @classmethod
    def from_proto(cls, s) -> "Selection":
        """Converts the API message (private to the package)."""
        return cls(s.user, list(s.nodes), [link_from_proto(l) for l in s.branches])


@dataclasses.dataclass(frozen=True)
class Presence:
    """A user who has the document open, their selection and colour."""

    user: str
    selected_nodes: List[int]
    selected_branches: List[Link]
    color: str
    sessions: int

    @classmethod
    def from_proto(cls, p) -> "Presence":
        """Converts the API message (private to the package)."""
        return cls(p.user, list(p.selected_nodes),
                   [link_from_proto(l) for l in p.selected_branches], p.color, p.sessions)


@dataclasses.dataclass(frozen=True)
class Comment:
    """A review comment, anchored to a node, a branch or (neither) the
    document. ``position`` is the anchor's position when the comment was made
    or last anchored (kept when the node is deleted).

    Attributes:
        resolved_by: the user who resolved it, None while it is open
            (reopening clears it).
        resolved_time_ms: when it was resolved, 0 while it is open
            (:attr:`resolved_time` as a datetime).
        reply_to: for a reply, the id of its thread's first comment (a reply
            to a reply joins the same thread); None for a thread's first
            comment. A reply has the anchor of its thread.
        orphaned: its node is gone (removed by a later revision): the comment
            keeps its node id and last position, and is anchored again when
            the node comes back (an undo of the removal).
    """

    id: str
    author: str
    text: str
    resolved: bool
    node: Optional[int]
    branch: Optional[Link]
    position: Optional[Vec3]
    create_time_ms: int
    update_time_ms: int
    revision: int
    resolved_by: Optional[str] = None
    resolved_time_ms: int = 0
    reply_to: Optional[str] = None
    orphaned: bool = False

    @property
    def resolved_time(self) -> Optional[datetime.datetime]:
        """When it was resolved (UTC), None while it is open."""
        return _time(self.resolved_time_ms) if self.resolved_time_ms else None

    @property
    def is_reply(self) -> bool:
        """True for a reply (``reply_to`` is set)."""
        return self.reply_to is not None

    @classmethod
    def from_proto(cls, c) -> "Comment":
        """Converts the API message (private to the package)."""
        return cls(c.id, c.author, c.text, c.resolved,
                   c.node if c.HasField("node") else None,
                   link_from_proto(c.branch) if c.HasField("branch") else None,
                   vec3_from_proto(c.position) if c.HasField("position") else None,
                   c.create_time_ms, c.update_time_ms, c.revision,
                   c.resolved_by or None, c.resolved_time_ms, c.reply_to or None,
                   c.orphaned)


@dataclasses.dataclass(frozen=True)
class ReviewCoverage:
    """One user's review marks on a document.

    Attributes:
        user: the reviewer.
        fresh: current nodes carrying a fresh mark of the user.
        coverage: ``fresh`` / the document's nodes (0 without nodes).
        stale: marks of the user gone stale (their node changed or was
            removed since the review).
    """

    user: str
    fresh: int
    coverage: float
    stale: int

    @classmethod
    def from_proto(cls, c) -> "ReviewCoverage":
        """Converts the API message (private to the package)."""
        return cls(c.user, c.fresh, c.coverage, c.stale)


@dataclasses.dataclass(frozen=True)
class StaleReviews:
    """Marks of one user made stale by one revision.

    Attributes:
        user: the reviewer whose marks went stale.
        nodes: their node ids, increasing (removed nodes too).
        changed_by: the author of the first revision that changed them after
            the review.
        revision: that revision.
    """

    user: str
    nodes: List[int]
    changed_by: str
    revision: int

    @classmethod
    def from_proto(cls, s) -> "StaleReviews":
        """Converts the API message (private to the package)."""
        return cls(s.user, list(s.nodes), s.changed_by, s.revision)


@dataclasses.dataclass(frozen=True)
class ReviewStatus:
    """The review marks of a document: coverage per user and for the team,
    and the marks gone stale (see :meth:`Document.review_status`).

    A mark says "this user reviewed this node at this revision". It goes
    stale when a later revision changes what was reviewed: the node's
    position, radius, type or tags, its links, or removes it; locking and
    the articulation flag leave it fresh. Marking again makes it fresh.

    Attributes:
        document: the document's id.
        revision: the document's revision the status was computed at (marks
            make no revision).
        nodes: the document's node count, the denominator of every coverage.
        users: a :class:`ReviewCoverage` for every user with marks, by name.
        any_nodes: current nodes with a fresh mark of anyone.
        any: ``any_nodes`` / ``nodes``, the team's coverage (0 without nodes).
        stale: a :class:`StaleReviews` per user and revision that made marks
            stale (by user, then revision).
        changed: after :meth:`Document.review` or
            :meth:`Document.clear_review`, the nodes whose mark that call
            changed (a node already freshly marked by the caller at this
            revision, or one without a mark to clear, is not listed); empty
            from :meth:`Document.review_status`.
        marks: with ``review_status(include_marks=True)``, each user's
            freshly marked nodes ({user: [node, ...]} increasing); else empty.
    """

    document: str
    revision: int
    nodes: int
    users: List[ReviewCoverage]
    any_nodes: int
    any: float
    stale: List[StaleReviews]
    changed: List[int]
    marks: Dict[str, List[int]] = dataclasses.field(default_factory=dict)

    @property
    def coverage(self) -> Dict[str, float]:
        """Each user's coverage: {user: fraction of the nodes with a fresh
        mark of theirs}."""
        return {u.user: u.coverage for u in self.users}

    def user(self, name: str) -> Optional[ReviewCoverage]:
        """The ReviewCoverage of user `name`, None when they have no marks."""
        return next((u for u in self.users if u.user == name), None)

    @classmethod
    def from_proto(cls, s) -> "ReviewStatus":
        """Converts the API message (private to the package)."""
        return cls(s.document, s.revision, s.nodes,
                   [ReviewCoverage.from_proto(u) for u in s.users], s.any_fresh, s.any,
                   [StaleReviews.from_proto(x) for x in s.stale], list(s.changed),
                   {m.user: list(m.nodes) for m in s.marks})


@dataclasses.dataclass(frozen=True)
class NextUnreviewed:
    """The next branch to review (see :meth:`Document.next_unreviewed`).

    Attributes:
        branch: the branch's canonical reference (a, b) (its first link, the
            name other calls take as ``branch=``), or None for an isolated
            node.
        nodes: its nodes without a fresh mark, in branch order.
        remaining: how many branches (and isolated nodes) still have such
            nodes, this one included.
    """

    branch: Optional[Link]
    nodes: List[int]
    remaining: int

    @classmethod
    def from_proto(cls, r) -> Optional["NextUnreviewed"]:
        """Converts the API message (private to the package); None when
        nothing is left to review."""
        if not r.found:
            return None
        return cls(link_from_proto(r.branch) if r.HasField("branch") else None,
                   list(r.nodes), r.remaining)


@dataclasses.dataclass(frozen=True)
class Revision:
    """One committed revision in the history, or (with
    ``history(annotations=True)``) a comment or review change listed beside
    them.

    Attributes:
        revision: the revision; for an annotation, the revision that was
            current when it was made (annotations make no revision).
        kind: "edit", "undo", "redo", "restore", "import" or "create"; for
            annotations "comment" or "review".
        op: operation names of the batch joined by "+"; for annotations
            "comment", "reply", "edit-comment", "resolve", "reopen",
            "delete-comment", "review" or "clear-review".
        summary: "+1 node, -2 links"; for annotations what it was about
            ('c3 on node 5: "off centre"', "12 nodes of branch 3-9").
        delta: the Delta, when asked for (include_deltas), else None.
        of_revision: for an undo or redo, the revision whose step it undid
            or redid; for a restore, the revision it restored; else None.
        comment: for kind "comment", the comment's id; else None.
        nodes: for kind "review", how many nodes' marks changed; else None.
    """

    revision: int
    author: str
    time_ms: int
    op: str
    kind: str
    summary: str
    delta: Optional[Delta]
    of_revision: Optional[int] = None
    comment: Optional[str] = None
    nodes: Optional[int] = None

    @property
    def is_annotation(self) -> bool:
        """True for a comment or review change (not a revision of its own)."""
        return self.kind in ("comment", "review")

    @property
    def time(self) -> datetime.datetime:
        """The commit time (UTC)."""
        return _time(self.time_ms)

    @classmethod
    def from_proto(cls, r, with_delta: bool) -> "Revision":
        """Converts the API message (private to the package)."""
        return cls(r.revision, r.author, r.time_ms, r.op, r.kind, r.summary,
                   Delta.from_proto(r.delta) if with_delta and r.kind not in
                   ("comment", "review") else None,
                   r.of_revision if r.HasField("of_revision") else None,
                   r.comment if r.kind == "comment" else None,
                   r.nodes if r.kind == "review" else None)


@dataclasses.dataclass(frozen=True)
class Progress:
    """A progress step of a long operation (fraction in [0, 1], -1 unknown)."""

    stage: str
    fraction: float
    message: str

    @classmethod
    def from_proto(cls, p) -> "Progress":
        """Converts the API message (private to the package)."""
        return cls(p.stage, p.fraction, p.message)


class LinkSet(collections.abc.Set):
    """A read-only set of links (a, b), a < b."""

    __slots__ = ("_links",)

    def __init__(self, links=()):
        self._links = links if isinstance(links, (set, frozenset)) else set(links)

    def __contains__(self, link) -> bool:
        try:
            a, b = link
        except (TypeError, ValueError):
            return False
        return ((a, b) if a <= b else (b, a)) in self._links

    def __iter__(self):
        return iter(self._links)

    def __len__(self) -> int:
        return len(self._links)

    def __repr__(self) -> str:
        return f"LinkSet({sorted(self._links)!r})"

    def neighbors(self, node: int) -> List[int]:
        """The nodes linked to `node` (a scan: O(links))."""
        return sorted(b if a == node else a for a, b in self._links if node in (a, b))


def require_numpy():
    """The numpy module, for the arrays; an ImportError that says how to get
    it when it is not installed (the rest of the package does not need it)."""
    try:
        import numpy as np
    except ImportError as e:
        raise ImportError(
            "the skeleton arrays (positions, radii, node_ids, link_array, link_rows) need "
            "NumPy, which is not installed: install python3-numpy (apt-get install "
            "python3-numpy), or numpy into a virtual environment; the rest of skeletonlab "
            "works without it", name="numpy") from e
    return np


def _read_only(array):
    array.flags.writeable = False
    return array


@dataclasses.dataclass(frozen=True)
class SkeletonState:
    """A whole skeleton at one revision: nodes (id -> Node, read-only),
    links (a LinkSet) and the next node id.

    The same skeleton as NumPy arrays (NumPy is needed for these only; an
    ImportError saying so without it): :attr:`node_ids`, :attr:`positions`
    and :attr:`radii` have one row per node in increasing id order,
    :attr:`link_array` one row per link, and :attr:`link_rows` the links as
    row numbers into the others (``positions[state.link_rows]`` is an
    m x 2 x 3 array of segment ends). They are made on first use, all from
    this one revision, and are read-only (``.copy()`` for an array to change).
    """

    revision: int
    nodes: Mapping[int, Node]
    links: LinkSet
    next_id: int

    @functools.cached_property
    def _arrays(self):
        np = require_numpy()
        ids = sorted(self.nodes)
        nodes = self.nodes
        n = len(ids)
        node_ids = np.array(ids, dtype=np.uint64).reshape(n)
        positions = np.array([nodes[i].position for i in ids],
                             dtype=np.float64).reshape(n, 3)
        radii = np.fromiter((nodes[i].radius for i in ids), dtype=np.float64, count=n)
        links = sorted(self.links)
        link_array = np.array(links, dtype=np.uint64).reshape(len(links), 2)
        link_rows = np.searchsorted(node_ids, link_array).astype(np.int64)
        return tuple(_read_only(a) for a in (node_ids, positions, radii, link_array, link_rows))

    @property
    def node_ids(self):
        """The node ids, increasing: an array of n uint64, the row order of
        :attr:`positions` and :attr:`radii`."""
        return self._arrays[0]

    @property
    def positions(self):
        """The node positions: an n x 3 float64 array (x, y, z per row), rows
        in the order of :attr:`node_ids`."""
        return self._arrays[1]

    @property
    def radii(self):
        """The node radii: an array of n float64, in the order of :attr:`node_ids`."""
        return self._arrays[2]

    @property
    def link_array(self):
        """The links: an m x 2 uint64 array of node ids (a, b), a < b, rows
        sorted."""
        return self._arrays[3]

    @property
    def link_rows(self):
        """The links as row numbers into :attr:`positions`, :attr:`radii`
        and :attr:`node_ids`: an m x 2 int64 array, in the order of
        :attr:`link_array`."""
        return self._arrays[4]

    def same_as(self, other: "SkeletonState", tolerance: float = 0.0) -> bool:
        """True when both hold the same nodes (positions and radii within
        `tolerance`; flags, types, tags and locks equal) and links; revisions
        are not compared."""
        if self.nodes.keys() != other.nodes.keys() or set(self.links) != set(other.links):
            return False
        for nid, a in self.nodes.items():
            b = other.nodes[nid]
            if a.articulation != b.articulation or not _close(a.radius, b.radius, tolerance):
                return False
            if (a.type, a.tags, a.locked) != (b.type, b.tags, b.locked):
                return False
            if not all(_close(p, q, tolerance) for p, q in zip(a.position, b.position)):
                return False
        return True


def _close(a: float, b: float, tolerance: float) -> bool:
    return a == b or abs(a - b) <= tolerance or (math.isnan(a) and math.isnan(b))


def degrees(nodes, links) -> Dict[int, int]:
    """The number of links at every node id of `nodes` (any iterable of
    ids), from links (a, b)."""
    out = dict.fromkeys(nodes, 0)
    for a, b in links:
        if a in out:
            out[a] += 1
        if b in out:
            out[b] += 1
    return out


def skeleton_from_proto(s, revision: int) -> SkeletonState:
    """A SkeletonState from a types_pb2.Skeleton (nodes with their degree)."""
    links = {link_from_proto(l) for l in s.links}
    degree = degrees((n.id for n in s.nodes), links)
    nodes = {n.id: node_from_proto(n, degree[n.id]) for n in s.nodes}
    return SkeletonState(revision, _freeze(nodes), LinkSet(links), s.next_id)


def _freeze(d: dict) -> Mapping:
    return _types.MappingProxyType(d)


# ---------------------------------------------------------------- watch events

@dataclasses.dataclass(frozen=True)
class SnapshotEvent:
    """The whole document: the first event of a feed, or a resync.

    Attributes:
        reason: "initial" or "resync" (the watcher fell behind).
        skeleton: a SkeletonState, or None when include_skeleton was false.
    """

    kind = "snapshot"
    reason: str
    revision: int
    document: DocumentInfo
    skeleton: Optional[SkeletonState]
    comments: List[Comment]
    presence: List[Presence]


@dataclasses.dataclass(frozen=True)
class ChangeEvent:
    """A committed revision: who, when, which operation, and its delta."""

    kind = "change"
    revision: int
    author: str
    time_ms: int
    op: str
    delta: Delta

    @property
    def time(self) -> datetime.datetime:
        """The commit time (UTC)."""
        return _time(self.time_ms)


@dataclasses.dataclass(frozen=True)
class PresenceEvent:
    """Who has the document open and their selections (sent whole)."""

    kind = "presence"
    presence: List[Presence]


@dataclasses.dataclass(frozen=True)
class CommentEvent:
    """A comment was added, edited, resolved, reopened or deleted
    (``action`` is "added", "edited", "resolved", "reopened" or "deleted")."""

    kind = "comment"
    action: str
    comment: Comment
    user: str


@dataclasses.dataclass(frozen=True)
class ReviewEvent:
    """A user marked nodes reviewed or cleared marks (``action`` is
    "marked" or "cleared"). Marks make no revision: ``revision`` is the
    document's revision the marks were made at.

    Attributes:
        nodes: the nodes whose mark changed, increasing.
    """

    kind = "review"
    action: str
    user: str
    nodes: List[int]
    revision: int
    time_ms: int

    @property
    def time(self) -> datetime.datetime:
        """When the marks were made or cleared (UTC)."""
        return _time(self.time_ms)


@dataclasses.dataclass(frozen=True)
class HeartbeatEvent:
    """Nothing happened for a while; ``revision`` is current."""

    kind = "heartbeat"
    revision: int
    time_ms: int


def event_from_proto(e):
    """A typed event from a documents_pb2.WatchEvent (None for an empty one)."""
    which = e.WhichOneof("event")
    if which == "snapshot":
        s = e.snapshot
        reason = documents_pb2.Snapshot.Reason.Name(s.reason).lower()
        skeleton = skeleton_from_proto(s.skeleton, s.revision) if s.HasField("skeleton") else None
        return SnapshotEvent(reason, s.revision, DocumentInfo.from_proto(s.document), skeleton,
                             [Comment.from_proto(c) for c in s.comments],
                             [Presence.from_proto(p) for p in s.presence])
    if which == "change":
        c = e.change
        return ChangeEvent(c.revision, c.author, c.time_ms, c.op, Delta.from_proto(c.delta))
    if which == "presence":
        return PresenceEvent([Presence.from_proto(p) for p in e.presence.presence])
    if which == "comment":
        c = e.comment
        action = documents_pb2.CommentEvent.Kind.Name(c.kind).lower()
        return CommentEvent(action, Comment.from_proto(c.comment), c.user)
    if which == "review":
        r = e.review
        action = documents_pb2.ReviewEvent.Kind.Name(r.kind).lower()
        return ReviewEvent(action, r.user, list(r.nodes), r.revision, r.time_ms)
    if which == "heartbeat":
        return HeartbeatEvent(e.heartbeat.revision, e.heartbeat.time_ms)
    return None


def build_skeleton(nodes: Union[None, Mapping, Iterable], links: Optional[Iterable],
                   next_id: Optional[int], out) -> None:
    """Fills a types_pb2.Skeleton from Python values (see Client.create)."""
    if nodes is not None:
        items = nodes.values() if isinstance(nodes, Mapping) else nodes
        for node in items:
            node_to_proto(node, out.nodes.add())
    for link in links or ():
        link_to_proto(link, out.links.add(), "a link")
    if next_id is not None:
        out.next_id = _node_id(next_id)
