"""What the API's descriptor says about operations, enums and formats.

The ``.proto`` files are the one description of the editing operations
(``proto/skeletonlab/v1/operations.proto`` with the options of
``options.proto``): every field of the ``Command`` oneof is an operation
(its name, group and flags in an ``OperationInfo``), its message's fields are
the operation's parameters (``ParamInfo``), and the values of
``SkeletonFormat`` name the skeleton file formats (``FormatInfo``).  This
module reads them, together with the comments of the ``.proto`` files (the
build embeds their ``FileDescriptorSet`` with source info in
``skeletonlab._proto.api_descriptor``), so that the package keeps no table of
its own: :mod:`skeletonlab.operations` builds one method per operation from
:func:`operations`, and :mod:`skeletonlab.model` takes its format names and
file endings from :func:`formats`.

Everything here is computed once, at import.
"""

import dataclasses
import keyword
from typing import Dict, List, Optional, Tuple

from google.protobuf import descriptor_pb2
from google.protobuf import descriptor_pool

from skeletonlab._proto import api_descriptor
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab._proto.v1 import operations_pb2
from skeletonlab._proto.v1 import options_pb2
from skeletonlab._proto.v1 import types_pb2

__all__ = [
    "Operation", "Param", "Format", "operations", "find_operation", "comment",
    "enum_names", "enum_number", "enum_name", "real_oneof", "formats",
    "format_by_name", "format_by_number", "format_from_path", "find_enum",
    "named_numbers", "node_types",
]

# Field numbers of descriptor.proto, as they appear in SourceCodeInfo paths.
_FILE_MESSAGE, _FILE_ENUM, _FILE_SERVICE = 4, 5, 6
_MESSAGE_FIELD, _MESSAGE_NESTED, _MESSAGE_ENUM, _MESSAGE_ONEOF = 2, 3, 4, 8
_ENUM_VALUE = 2
_SERVICE_METHOD = 2


def _fold(text: str) -> str:
    """A comment on one line: runs of white space become one space."""
    return " ".join(text.split())


def _read_descriptor_set():
    """(comments by full name, FieldDescriptorProto by full name)."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(api_descriptor.DESCRIPTOR_SET)
    comments: Dict[str, str] = {}
    fields: Dict[str, descriptor_pb2.FieldDescriptorProto] = {}
    for f in fds.file:
        locations = {tuple(loc.path): loc for loc in f.source_code_info.location}

        def add(path, name):
            loc = locations.get(tuple(path))
            if loc is None:
                return
            text = _fold(loc.leading_comments) or _fold(loc.trailing_comments)
            if text:
                comments[name] = text

        def enum(e, path, scope):
            full = f"{scope}.{e.name}" if scope else e.name
            add(path, full)
            for i, v in enumerate(e.value):
                add(path + [_ENUM_VALUE, i], f"{full}.{v.name}")

        def message(m, path, scope):
            full = f"{scope}.{m.name}" if scope else m.name
            add(path, full)
            for i, fd in enumerate(m.field):
                add(path + [_MESSAGE_FIELD, i], f"{full}.{fd.name}")
                fields[f"{full}.{fd.name}"] = fd
            for i, o in enumerate(m.oneof_decl):
                add(path + [_MESSAGE_ONEOF, i], f"{full}.{o.name}")
            for i, nested in enumerate(m.nested_type):
                message(nested, path + [_MESSAGE_NESTED, i], full)
            for i, e in enumerate(m.enum_type):
                enum(e, path + [_MESSAGE_ENUM, i], full)

        for i, m in enumerate(f.message_type):
            message(m, [_FILE_MESSAGE, i], f.package)
        for i, e in enumerate(f.enum_type):
            enum(e, [_FILE_ENUM, i], f.package)
        for i, s in enumerate(f.service):
            full = f"{f.package}.{s.name}" if f.package else s.name
            add([_FILE_SERVICE, i], full)
            for j, method in enumerate(s.method):
                add([_FILE_SERVICE, i, _SERVICE_METHOD, j], f"{full}.{method.name}")
    return comments, fields


_COMMENTS, _FIELD_PROTOS = _read_descriptor_set()


def comment(full_name: str) -> str:
    """The comment of a message, field, oneof, enum, service or method of
    the API by its full name ("skeletonlab.v1.ResampleOp.count"), on one
    line; an enum value's is under its enum's full name and its own name
    ("skeletonlab.v1.SkeletonFormat.SKEL"). "" when there is none."""
    return _COMMENTS.get(full_name, "")


def real_oneof(field):
    """The proto ``oneof`` a field belongs to (a OneofDescriptor), or None,
    also for a proto3 ``optional`` field (whose oneof is synthetic)."""
    oneof = field.containing_oneof
    if oneof is None:
        return None
    proto = _FIELD_PROTOS.get(field.full_name)
    if proto is not None:
        return None if proto.proto3_optional else oneof
    synthetic = len(oneof.fields) == 1 and oneof.name.lstrip("X") == "_" + field.name
    return None if synthetic else oneof


# ---------------------------------------------------------------- enums

def _descriptor_of(enum):
    return getattr(enum, "DESCRIPTOR", enum)


def _prefix(enum) -> str:
    """The prefix every named value shares with the zero value's
    ``..._UNSPECIFIED`` ("NODE_KIND_"), else ""."""
    values = enum.values
    if not values or values[0].number != 0 or not values[0].name.endswith("UNSPECIFIED"):
        return ""
    prefix = values[0].name[:-len("UNSPECIFIED")]
    named = [v for v in values if v.number != 0]
    if prefix and named and all(v.name.startswith(prefix) for v in named):
        return prefix
    return ""


def _short(enum, value_name: str) -> str:
    prefix = _prefix(enum)
    return value_name[len(prefix):] if prefix and value_name.startswith(prefix) else value_name


def enum_names(enum, sep: str = "_") -> List[str]:
    """The lower-case names of an enum's values other than 0 (the
    unspecified one), without the prefix they share with it, in declaration
    order: ["set", "scale", "add"]; ["leaf", ...] for NODE_KIND_LEAF, ...
    `enum` is an EnumDescriptor or a generated enum (``X.DESCRIPTOR``)."""
    enum = _descriptor_of(enum)
    return [_short(enum, v.name).lower().replace("_", sep) for v in enum.values if v.number != 0]


def enum_number(enum, name) -> Optional[int]:
    """The number of the value a case-insensitive name stands for, with
    "-", "_" or " " between words and with or without the shared prefix
    ("keep-a", "KEEP_A", "leaf", "NODE_KIND_LEAF"); None for an unknown
    name and for the unspecified value."""
    enum = _descriptor_of(enum)
    key = str(name).strip().upper().replace("-", "_").replace(" ", "_")
    prefix = _prefix(enum)
    for v in enum.values:
        if v.number != 0 and (v.name == key or (prefix and v.name == prefix + key)):
            return v.number
    return None


def enum_name(enum, number: int, sep: str = "_") -> str:
    """The lower-case short name of an enum number ("" for 0 or unknown)."""
    enum = _descriptor_of(enum)
    v = enum.values_by_number.get(number)
    if v is None or number == 0:
        return ""
    return _short(enum, v.name).lower().replace("_", sep)


def find_enum(full_name: str):
    """The EnumDescriptor of the API's enum with this full name
    ("skeletonlab.v1.NodeType"), or None."""
    try:
        return descriptor_pool.Default().FindEnumTypeByName(str(full_name))
    except KeyError:
        return None


def named_numbers(enum) -> Dict[str, int]:
    """The names of numbers that have names, such as the SWC node types
    (``ParamInfo.value_names``): every value of the enum, 0 included, by its
    lower-case name with words joined by "_", in declaration order
    ({"undefined": 0, "soma": 1, ..., "basal_dendrite": 3, ...}). The numbers
    are not limited to these: 7 and up are custom node types."""
    enum = _descriptor_of(enum)
    return {v.name.lower(): v.number for v in enum.values}


def node_types() -> Dict[str, int]:
    """The named SWC node types (``NodeType``): {"undefined": 0, "soma": 1,
    "axon": 2, "basal_dendrite": 3, "apical_dendrite": 4, "fork_point": 5,
    "end_point": 6}."""
    return named_numbers(types_pb2.NodeType)


# ---------------------------------------------------------------- operations

@dataclasses.dataclass(frozen=True)
class Param:
    """One field of an operation's message.

    Attributes:
        name: the field's name, which is the Python parameter's name (with a
            trailing "_" when the name is a Python keyword).
        field: its FieldDescriptor.
        info: its ParamInfo option (cli_name, required, alias, ...).
        comment: its comment in operations.proto (the help text).
        oneof: the name of the proto oneof it belongs to, or None.
    """

    name: str
    field: object
    info: object
    comment: str
    oneof: Optional[str]

    @property
    def python_name(self) -> str:
        """The Python parameter's name."""
        return self.name + "_" if keyword.iskeyword(self.name) else self.name

    @property
    def value_names(self):
        """The EnumDescriptor whose values name this number's values (the
        field's ``value_names``, such as NodeType for ``set_type``'s
        ``type``), or None."""
        name = self.info.value_names
        return find_enum(name) if name else None


@dataclasses.dataclass(frozen=True)
class Operation:
    """One editing operation: a field of the ``Command`` oneof.

    Attributes:
        name: the name in the CLI, recipes and reports ("remove-spurious").
        method: the Python method's name, the oneof field's ("remove_spurious").
        group: "node", "branch", "skeleton" or "mesh".
        long_running, needs_mesh, read_only: the OperationInfo flags.
        python_signature: the method's parameters as Python writes them ("" for
            every field in order, defaulting to None).
        needs_one_of: groups of field names of which a command needs one.
        summary: the one-line summary (the oneof field's comment).
        description: the longer text (the message's comment).
        field: the Command oneof field's FieldDescriptor.
        message: the operation message's Descriptor.
        params: the message's fields, in declaration order.
    """

    name: str
    method: str
    group: str
    long_running: bool
    needs_mesh: bool
    read_only: bool
    python_signature: str
    needs_one_of: Tuple[Tuple[str, ...], ...]
    summary: str
    description: str
    field: object
    message: object
    params: Tuple[Param, ...]

    def param(self, name: str) -> Optional[Param]:
        """The parameter (field) called `name`, or None."""
        for p in self.params:
            if p.name == name or p.python_name == name:
                return p
        return None


def _build_operations() -> Tuple[Operation, ...]:
    out = []
    for f in operations_pb2.Command.DESCRIPTOR.oneofs_by_name["op"].fields:
        info = f.GetOptions().Extensions[options_pb2.operation]
        m = f.message_type
        params = []
        for field in m.fields:
            oneof = real_oneof(field)
            params.append(Param(field.name, field,
                                field.GetOptions().Extensions[options_pb2.param],
                                comment(field.full_name), oneof.name if oneof else None))
        out.append(Operation(
            name=info.name or f.name.replace("_", "-"),
            method=f.name,
            group=enum_name(options_pb2.OperationGroup, info.group) or "unspecified",
            long_running=info.long_running,
            needs_mesh=info.needs_mesh,
            read_only=info.read_only,
            python_signature=info.python_signature,
            needs_one_of=tuple(tuple(g.split()) for g in info.needs_one_of if g.split()),
            summary=comment(f.full_name).rstrip("."),
            description=comment(m.full_name),
            field=f,
            message=m,
            params=tuple(params)))
    return tuple(out)


_OPERATIONS = _build_operations()


def operations() -> List[Operation]:
    """Every operation, in the order of the Command oneof."""
    return list(_OPERATIONS)


def find_operation(name) -> Optional[Operation]:
    """The operation with this name ("remove-spurious") or method name
    ("remove_spurious"), or None."""
    key = str(name).strip()
    snake = key.replace("-", "_")
    for op in _OPERATIONS:
        if key == op.name or snake == op.method:
            return op
    return None


# ---------------------------------------------------------------- formats

@dataclasses.dataclass(frozen=True)
class Format:
    """A skeleton file format (a SkeletonFormat value with its FormatInfo).

    Attributes:
        name: the name in the CLI, the API and reports ("polylines").
        number: the SkeletonFormat value.
        extensions: the lower-case file endings that select it
            (".polylines.txt", ...).
        description: the value's comment.
    """

    name: str
    number: int
    extensions: Tuple[str, ...]
    description: str


def _build_formats() -> Tuple[Format, ...]:
    enum = documents_pb2.SkeletonFormat.DESCRIPTOR
    out = []
    for v in enum.values:
        if v.number == 0 or not v.GetOptions().HasExtension(options_pb2.format):
            continue
        info = v.GetOptions().Extensions[options_pb2.format]
        out.append(Format(info.name, v.number, tuple(e.lower() for e in info.extensions),
                          comment(f"{enum.full_name}.{v.name}")))
    return tuple(out)


_FORMATS = _build_formats()


def formats() -> List[Format]:
    """The skeleton file formats, in the order of SkeletonFormat."""
    return list(_FORMATS)


def format_by_name(name) -> Optional[Format]:
    """The format called `name` (case-insensitive), or None."""
    key = str(name).strip().lower()
    for f in _FORMATS:
        if f.name == key:
            return f
    return None


def format_by_number(number: int) -> Optional[Format]:
    """The format of a SkeletonFormat value, or None."""
    for f in _FORMATS:
        if f.number == number:
            return f
    return None


def format_from_path(path) -> Optional[Format]:
    """The format a file name's ending selects (the longest ending that
    matches), or None."""
    lower = str(path).lower()
    best, length = None, 0
    for f in _FORMATS:
        for ext in f.extensions:
            if len(ext) > length and lower.endswith(ext):
                best, length = f, len(ext)
    return best
