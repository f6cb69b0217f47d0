"""One method per editing operation, made from the API's descriptor.

:class:`Operations` is shared by :class:`~skeletonlab.Document` (each call is
one revision and one undo step) and :class:`~skeletonlab.document.Batch`
(calls are collected and committed together).  Its methods are not written
here: at import, every field of the ``Command`` oneof in
``proto/skeletonlab/v1/operations.proto`` becomes a method of the same name,
with the parameters, positional order and defaults of its
``python_signature`` (every field of the message, defaulting to None, when
that is empty) and a docstring made from the ``.proto`` comments (see
:mod:`skeletonlab.catalog`).  A new operation in the ``.proto`` file needs no
change here.

A parameter left at ``None`` takes the server's documented default, and
tolerances default to values relative to the skeleton's size or radii.
Values are converted by the field's type (docs/architecture.md, "How a field
becomes a client parameter"):

* node ids are ints; a repeated id field (``nodes``) takes a list or a single id;
* a branch is named by any one of its links: ``(a, b)``, ``[a, b]`` or
  ``"a-b"``; a branch list (``branches``) takes a list of them, its singular
  (``branch``) a single one;
* vectors are any 3-sequence ``(x, y, z)`` in model units;
* rotations are ``(axis, angle)`` (radians), ``(w, x, y, z)``, or
  :class:`~skeletonlab.AxisAngle` / :class:`~skeletonlab.Quaternion`;
* enum choices are case-insensitive names (``policy="transfer"``,
  ``method="sqem"``, ``position="keep-a"``);
* a number whose values have names (the field's ``value_names``: the SWC
  node type of ``set_type``) takes the number or a name, case-insensitive
  (``type=1``, ``type="soma"``, ``type="basal-dendrite"``, ``type=7``);
* a set of node types (``protect_types`` of the automatic operations) is a
  list or tuple of such numbers or names (``protect_types=[1, "axon"]``);
  ``[]``, ``()`` or ``"none"`` protect no type (locked nodes only), and
  None leaves the server's default (somas, type 1);
* of the members of a proto ``oneof`` (alternative targets, such as a count
  or a spacing) exactly one must be given.

Malformed parameters raise :class:`~skeletonlab.InvalidArgument` (reason
``BAD_PARAMETER``) before anything is sent.

Every method also takes the keyword-only options of :meth:`Document.apply`
(``expected_revision``, ``request_id``, ``validate_only``, ``merge_key``,
``progress``, ``timeout``) when called on a document, and returns an
:class:`~skeletonlab.OpResult` (revision, delta, report).  Inside a batch they
return ``None``; the batch's ``result`` holds the outcome.
"""

import ast
import collections.abc
import inspect
import keyword
import numbers
import re
import textwrap

from google.protobuf import json_format
from google.protobuf import message as _message
from google.protobuf.descriptor import FieldDescriptor as _FD

from skeletonlab import catalog
from skeletonlab._proto.v1 import operations_pb2 as ops_pb2
from skeletonlab._proto.v1 import options_pb2
from skeletonlab._proto.v1 import types_pb2
from skeletonlab.errors import bad_parameter
from skeletonlab.model import (enum_value, link_to_proto, named_number, node_id, node_ids,
                               rotation_to_proto, type_set, vec3_to_proto)

__all__ = ["Operations"]

_INFO_TYPE = options_pb2.OperationInfo.DESCRIPTOR.full_name
_APPLY_OPTIONS_DOC = ("the keyword-only options of Document.apply (expected_revision, "
                      "request_id, validate_only, merge_key, progress, timeout)")


# ---------------------------------------------------------------- checks across fields

def _transfer_needs_a_target(values, message):
    if message.policy == ops_pb2.RemoveOp.TRANSFER and values.get("transfer_to") is None:
        raise bad_parameter('policy "transfer" needs transfer_to= (a neighbour)')


#: Checks between parameters that the descriptor cannot express, by operation
#: name; each is called with the Python values and the filled message.
_CROSS_FIELD_CHECKS = {
    "remove": _transfer_needs_a_target,
}


# ---------------------------------------------------------------- conversions

_INTEGER_TYPES = {_FD.TYPE_INT32, _FD.TYPE_INT64, _FD.TYPE_SINT32, _FD.TYPE_SINT64,
                  _FD.TYPE_SFIXED32, _FD.TYPE_SFIXED64}
_UNSIGNED_TYPES = {_FD.TYPE_UINT32, _FD.TYPE_FIXED32, _FD.TYPE_FIXED64}
_NUMBER_TYPES = {_FD.TYPE_DOUBLE, _FD.TYPE_FLOAT}


def _number(value, what):
    if isinstance(value, (bool, str, bytes)):
        raise bad_parameter(f"{what} must be a number, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise bad_parameter(f"{what} must be a number, got {value!r}") from None


def _integer(value, what, unsigned):
    kind = "a non-negative integer" if unsigned else "an integer"
    if isinstance(value, (bool, str, bytes)):
        raise bad_parameter(f"{what} is {kind}, got {value!r}")
    try:
        as_int = int(value)
    except (TypeError, ValueError, OverflowError):
        raise bad_parameter(f"{what} is {kind}, got {value!r}") from None
    if as_int != value or (unsigned and as_int < 0):
        raise bad_parameter(f"{what} is {kind}, got {value!r}")
    return as_int


def _flag(value, what):
    if isinstance(value, bool):
        return value
    if isinstance(value, numbers.Integral) and value in (0, 1):
        return bool(value)
    if type(value).__name__ == "bool_":  # numpy
        return bool(value)
    raise bad_parameter(f"{what} is True or False, got {value!r}")


def _scalar(field, value, what):
    t = field.type
    if t == _FD.TYPE_UINT64:  # node ids
        return node_id(value)
    if t in _UNSIGNED_TYPES:
        return _integer(value, what, True)
    if t in _INTEGER_TYPES:
        return _integer(value, what, False)
    if t in _NUMBER_TYPES:
        return _number(value, what)
    if t == _FD.TYPE_BOOL:
        return _flag(value, what)
    if t == _FD.TYPE_ENUM:
        return enum_value(field.enum_type, value, what)
    if t == _FD.TYPE_STRING:
        if not isinstance(value, str):
            raise bad_parameter(f"{what} is a string, got {value!r}")
        return value
    if t == _FD.TYPE_BYTES:
        if not isinstance(value, (bytes, bytearray)):
            raise bad_parameter(f"{what} is bytes, got {value!r}")
        return bytes(value)
    raise bad_parameter(f"{what}: a field of type {t} cannot be given from Python")


def _rotation(value, out, what):
    rotation_to_proto(value, out)


def _type_set(value, out, what):
    """A TypeSet from node types (numbers or names); given, even empty."""
    if isinstance(value, _message.Message) and value.DESCRIPTOR is out.DESCRIPTOR:
        out.CopyFrom(value)
        return
    if isinstance(value, collections.abc.Mapping):
        value = value.get("types", ())
    types = type_set(value, what)
    out.SetInParent()
    del out.types[:]
    out.types.extend(types)


def _node_type_names():
    return ", ".join(repr(n) for n in catalog.node_types())


#: Messages given as plain Python values, by full name.
_MESSAGE_CONVERTERS = {
    types_pb2.Vec3.DESCRIPTOR.full_name: vec3_to_proto,
    types_pb2.Link.DESCRIPTOR.full_name: link_to_proto,
    types_pb2.Rotation.DESCRIPTOR.full_name: _rotation,
    types_pb2.TypeSet.DESCRIPTOR.full_name: _type_set,
}

#: How the help text describes a value of these messages.
_MESSAGE_WORDING = {
    types_pb2.Vec3.DESCRIPTOR.full_name: ("(x, y, z)", "a list of (x, y, z)"),
    types_pb2.Link.DESCRIPTOR.full_name: ('a link (a, b) or "a-b"',
                                          'a list of links (a, b) or "a-b"'),
    types_pb2.Rotation.DESCRIPTOR.full_name: (
        "(axis, angle), (w, x, y, z), AxisAngle or Quaternion", "a list of rotations"),
    types_pb2.TypeSet.DESCRIPTOR.full_name: (
        "a list of node types, each a number or a name (" + _node_type_names() + "); "
        "[] for none (locked nodes only); None for the server's default",
        "a list of sets of node types"),
}


def _message_into(out, value, what):
    convert = _MESSAGE_CONVERTERS.get(out.DESCRIPTOR.full_name)
    if convert is not None:
        convert(value, out, what)
    elif isinstance(value, _message.Message) and value.DESCRIPTOR is out.DESCRIPTOR:
        out.CopyFrom(value)
    elif isinstance(value, collections.abc.Mapping):
        try:
            json_format.ParseDict(dict(value), out)
        except json_format.ParseError as e:
            raise bad_parameter(f"{what}: {e}") from None
    else:
        raise bad_parameter(f"{what} is a {out.DESCRIPTOR.name}, got {value!r}")


def _items(value):
    """A repeated parameter's values: a list, or one value alone."""
    if isinstance(value, (str, bytes, collections.abc.Mapping, _message.Message)):
        return [value]
    if isinstance(value, collections.abc.Iterable):
        return list(value)
    return [value]


def _fill(message, param, value, item_what):
    """Sets field `param` of `message` from a Python value (not None)."""
    f, what = param.field, param.python_name
    if f.label == _FD.LABEL_REPEATED:
        target = getattr(message, param.name)
        if f.type == _FD.TYPE_UINT64:
            target.extend(node_ids(value, what))
        elif f.type == _FD.TYPE_MESSAGE:
            for item in _items(value):
                _message_into(target.add(), item, item_what)
        else:
            target.extend(_scalar(f, item, what) for item in _items(value))
    elif f.type == _FD.TYPE_MESSAGE:
        _message_into(getattr(message, param.name), value, what)
    elif param.value_names is not None:
        setattr(message, param.name, named_number(param.value_names, value, what))
    else:
        setattr(message, param.name, _scalar(f, value, what))


def _is_set(message, field) -> bool:
    """Whether a command sets `field` (for needs_one_of groups)."""
    if field.label == _FD.LABEL_REPEATED:
        return len(getattr(message, field.name)) > 0
    if field.type == _FD.TYPE_MESSAGE or getattr(field, "has_presence", False):
        return message.HasField(field.name)
    return getattr(message, field.name) != field.default_value


def _alias(param):
    """The singular parameter of a repeated field ("branch" for `branches`), or None."""
    if param.field.label == _FD.LABEL_REPEATED and param.info.alias:
        alias = param.info.alias.replace("-", "_")
        if alias.isidentifier() and not keyword.iskeyword(alias):
            return alias
    return None


def _or_list(words):
    words = list(words)
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


# ---------------------------------------------------------------- one operation

class _Plan:
    """What a generated method needs at call time, computed at import."""

    def __init__(self, op):
        self.op = op
        self.aliases = {}        # field name -> its singular parameter
        self.item_what = {}      # field name -> how an error names one item
        for p in op.params:
            alias = _alias(p)
            if alias:
                self.aliases[p.name] = alias
            self.item_what[p.name] = f"a {alias}" if alias else f"an item of {p.python_name}"
        self.oneofs = {}         # oneof name -> [Param]
        for p in op.params:
            if p.oneof:
                self.oneofs.setdefault(p.oneof, []).append(p)
        self.needs_one_of = []
        for group in op.needs_one_of:
            params = [op.param(name) for name in group]
            missing = [n for n, p in zip(group, params) if p is None]
            if missing:
                raise RuntimeError(f"operation {op.name}: needs_one_of names "
                                   f"unknown fields {', '.join(missing)}")
            self.needs_one_of.append(params)
        self.cross_check = _CROSS_FIELD_CHECKS.get(op.name)

    def wording(self, param):
        alias = self.aliases.get(param.name)
        return f"{param.python_name}= (or {alias}=)" if alias else f"{param.python_name}="

    def build(self, values):
        """The Command for a call's parameter values (None: not given)."""
        op = self.op
        command = ops_pb2.Command()
        message = getattr(command, op.method)
        message.SetInParent()
        for members in self.oneofs.values():
            given = [p for p in members if values.get(p.python_name) is not None]
            if len(given) != 1:
                names = ", ".join(f"{p.python_name}=" for p in members)
                text = f"{op.method} needs exactly one of {names}"
                if given:
                    text += "; got " + " and ".join(f"{p.python_name}=" for p in given)
                raise bad_parameter(text)
        for p in op.params:
            value = values.get(p.python_name)
            alias = self.aliases.get(p.name)
            if alias is not None and values.get(alias) is not None:
                if value is not None:
                    raise bad_parameter(f"give {alias}= or {p.python_name}=, not both")
                value = [values[alias]]
            if value is None:
                if p.info.required:
                    raise bad_parameter(f"{op.method} needs {self.wording(p)}"
                                        + (f" ({p.comment})" if p.comment else ""))
                if p.info.default_true and p.field.type == _FD.TYPE_BOOL:
                    setattr(message, p.name, True)
                continue
            _fill(message, p, value, self.item_what[p.name])
            if (p.info.required and p.field.label == _FD.LABEL_REPEATED
                    and not len(getattr(message, p.name))):
                raise bad_parameter(f"{op.method} needs {self.wording(p)} (at least one, "
                                    f"got {value!r})")
        for group in self.needs_one_of:
            if not any(_is_set(message, p.field) for p in group):
                raise bad_parameter(f"{op.method} needs "
                                    f"{_or_list(self.wording(p) for p in group)}")
        if self.cross_check is not None:
            self.cross_check(values, message)
        return command


def _run(self, plan, values, options):
    return self._submit(plan.build(values), options)


def _parameters(op, plan):
    """[(name, kind, default or inspect.Parameter.empty)] of the method."""
    names = {p.python_name: p for p in op.params}
    aliases = {alias: field for field, alias in plan.aliases.items()}
    for alias in aliases:
        if alias in names:
            raise RuntimeError(f"operation {op.name}: alias {alias!r} is also a field")
    P = inspect.Parameter
    out = []
    if not op.python_signature.strip():
        return [(p.python_name, P.POSITIONAL_OR_KEYWORD, None) for p in op.params]
    try:
        tree = ast.parse(f"def _({op.python_signature}):\n    pass\n")
        args = tree.body[0].args
        if args.vararg or args.kwarg or getattr(args, "posonlyargs", []):
            raise ValueError("only named parameters")
        positional = [a.arg for a in args.args]
        defaults = [ast.literal_eval(d) for d in args.defaults]
        kw_defaults = [P.empty if d is None else ast.literal_eval(d) for d in args.kw_defaults]
    except (SyntaxError, ValueError) as e:
        raise RuntimeError(f"operation {op.name}: bad python_signature "
                           f"{op.python_signature!r}: {e}") from None
    first_default = len(positional) - len(defaults)
    for i, name in enumerate(positional):
        out.append((name, P.POSITIONAL_OR_KEYWORD,
                    defaults[i - first_default] if i >= first_default else P.empty))
    for a, d in zip(args.kwonlyargs, kw_defaults):
        out.append((a.arg, P.KEYWORD_ONLY, d))
    seen = set()
    for name, _, _ in out:
        if name not in names and name not in aliases:
            raise RuntimeError(f"operation {op.name}: python_signature names {name!r}, "
                               f"which is neither a field nor a field's alias")
        if name in seen or name == "self":
            raise RuntimeError(f"operation {op.name}: parameter {name!r} twice")
        seen.add(name)
    # Fields the signature leaves out are still accepted, by keyword.
    for p in op.params:
        if p.python_name not in seen:
            out.append((p.python_name, P.KEYWORD_ONLY, None))
    return out


def _type_wording(param, alias_item=False):
    f = param.field
    repeated = f.label == _FD.LABEL_REPEATED and not alias_item
    if f.type == _FD.TYPE_UINT64:
        return "node ids (a list or one id)" if repeated else "a node id"
    if f.type == _FD.TYPE_MESSAGE:
        words = _MESSAGE_WORDING.get(f.message_type.full_name)
        if words is None:
            return f"{'a list of ' if repeated else ''}{f.message_type.name}"
        return words[1] if repeated else words[0]
    names = param.value_names
    if names is not None:
        text = "a non-negative integer or a name: " + ", ".join(
            f"{n!r} ({v})" for n, v in catalog.named_numbers(names).items())
    elif f.type == _FD.TYPE_ENUM:
        text = "one of " + ", ".join(repr(n) for n in catalog.enum_names(f.enum_type))
    elif f.type == _FD.TYPE_BOOL:
        text = "True or False"
    elif f.type in _NUMBER_TYPES:
        text = "a number"
    elif f.type in _UNSIGNED_TYPES:
        text = "a non-negative integer"
    elif f.type in _INTEGER_TYPES:
        text = "an integer"
    else:
        text = "a string" if f.type == _FD.TYPE_STRING else "bytes"
    return f"a list, each {text}" if repeated else text


def _sentence(text):
    text = text.strip()
    if not text:
        return ""
    text = text[0].upper() + text[1:]
    return text if text.endswith((".", "!", "?")) else text + "."


def _python_words(op, plan):
    """A function rewriting the CLI's options in a comment ("--anchor",
    "--off") as the Python keywords ("anchor=", "on=False")."""
    words = {}
    for p in op.params:
        words.setdefault(p.name.replace("_", "-"), f"{p.python_name}=")
        if p.info.cli_name:
            shared = [q.python_name for q in op.params if q.info.cli_name == p.info.cli_name]
            words.setdefault(p.info.cli_name, ", ".join(f"{n}=" for n in shared))
        if p.info.negation:
            words.setdefault(p.info.negation, f"{p.python_name}=False")
        alias = plan.aliases.get(p.name)
        if alias:
            words.setdefault(p.info.alias, f"{alias}=")

    def rewrite(text):
        return re.sub(r"(?<![\w-])--([a-z][a-z0-9-]*)",
                      lambda m: words.get(m.group(1), m.group(0)), text)
    return rewrite


def _doc(op, plan, parameters, var_keyword):
    """The method's docstring, from the .proto comments."""
    width = 76
    words = _python_words(op, plan)
    paragraphs = [words(_sentence(op.summary)) or op.name]
    if op.description:
        paragraphs.append(textwrap.fill(words(op.description), width, break_on_hyphens=False))
    flags = [_sentence(catalog.comment(f"{_INFO_TYPE}.{flag}"))
             for flag in ("needs_mesh", "read_only") if getattr(op, flag)]
    if op.long_running:
        flags.append("Its cost grows with the whole document: pass ``progress=`` to "
                     "receive progress events.")
    if any(flags):
        paragraphs.append(textwrap.fill(" ".join(f for f in flags if f), width))
    by_field = {p.python_name: p for p in op.params}
    by_alias = {alias: op.param(field) for field, alias in plan.aliases.items()}
    lines = ["Args:"]
    for name, _, default in parameters:
        if name in by_alias:
            p = by_alias[name]
            text = (f"one {name} ({_type_wording(p, True)}), the same as "
                    f"{p.python_name}=[{name}]; not with {p.python_name}=.")
        else:
            p = by_field[name]
            text = words(p.comment)
            if text and not text.endswith((".", "?", "!")):
                text += "."
            text = f"{text} {_sentence(_type_wording(p))}".strip()
            if p.oneof:
                members = [m.python_name for m in plan.oneofs[p.oneof]]
                oneof_comment = catalog.comment(f"{op.message.full_name}.{p.oneof}")
                text += f" Exactly one of {', '.join(members)}"
                text += f" ({oneof_comment})." if oneof_comment else "."
            if p.info.required:
                text += " Required."
        lines.append(textwrap.fill(f"{name}: {text}", width, initial_indent="    ",
                                   subsequent_indent="        ", break_on_hyphens=False))
    lines.append(textwrap.fill(f"**{var_keyword}: {_APPLY_OPTIONS_DOC}.", width,
                               initial_indent="    ", subsequent_indent="        ",
                               break_on_hyphens=False))
    paragraphs.append("\n".join(lines))
    for group in plan.needs_one_of:
        paragraphs.append(textwrap.fill(
            f"Needs {_or_list(plan.wording(p) for p in group)}.", width))
    paragraphs.append("Returns:\n    An OpResult (None inside a batch).")
    return "\n\n".join(paragraphs) + "\n"


def _make_method(op):
    """The method of one operation, with its real signature and docstring."""
    plan = _Plan(op)
    parameters = _parameters(op, plan)
    names = [name for name, _, _ in parameters]
    var_keyword = "options"
    while var_keyword in names:
        var_keyword = "_" + var_keyword
    defaults = []
    source = ["self"]
    star = False
    for name, kind, default in parameters:
        if kind == inspect.Parameter.KEYWORD_ONLY and not star:
            source.append("*")
            star = True
        if default is inspect.Parameter.empty:
            source.append(name)
        else:
            source.append(f"{name}=_defaults[{len(defaults)}]")
            defaults.append(default)
    source.append(f"**{var_keyword}")
    values = ", ".join(f"{name!r}: {name}" for name in names)
    text = (f"def _method({', '.join(source)}):\n"
            f"    return _run(self, _plan, {{{values}}}, {var_keyword})\n")
    namespace = {"_run": _run, "_plan": plan, "_defaults": defaults}
    exec(compile(text, f"<skeletonlab operation {op.method}>", "exec"), namespace)
    method = namespace["_method"]
    method.__name__ = op.method
    method.__qualname__ = f"Operations.{op.method}"
    method.__module__ = __name__
    method.__doc__ = _doc(op, plan, parameters, var_keyword)
    return method


# ---------------------------------------------------------------- the class

class Operations:
    """The editing operations, one method per operation of the API (see the
    module's docstring). Subclasses provide ``_submit(command, options)``."""

    def _submit(self, command, options):  # pragma: no cover - abstract
        raise NotImplementedError

    def command(self, op_name, **params):
        """Runs an operation by its name (kebab case, as in the CLI and in
        reports) or its method name (snake case) with keyword parameters, as
        in a recipe (their names in snake or kebab case)."""
        op = catalog.find_operation(op_name)
        if op is None:
            raise bad_parameter(f"unknown operation {op_name!r}")
        snake = {}
        for key, value in params.items():
            name = str(key).replace("-", "_")
            if name in snake:
                raise bad_parameter(f"parameter {name} given twice ({key!r})")
            snake[name] = value
        return getattr(Operations, op.method)(self, **snake)


def _install():
    for op in catalog.operations():
        if op.method.startswith("_") or op.method in vars(Operations):
            raise RuntimeError(f"operation {op.name}: method name {op.method!r} is taken")
        setattr(Operations, op.method, _make_method(op))


_install()
