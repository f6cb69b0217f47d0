"""The operation methods, enum names and formats the package takes from the
API's descriptor (skeletonlab.catalog): one method per field of the Command
oneof with the signature of its python_signature and a docstring from the
.proto comments, the conversions by field type, the client-side checks, and
a few round trips through a real server."""

import ast
import inspect
import pydoc
import re

import pytest

import skeletonlab
from skeletonlab import catalog
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab._proto.v1 import operations_pb2
from skeletonlab._proto.v1 import options_pb2
from skeletonlab._proto.v1 import types_pb2
from skeletonlab.document import Batch, Document
from skeletonlab.model import enum_value, format_name, format_value
from skeletonlab.operations import Operations
from conftest import expect_replica_matches_server

COMMAND_FIELDS = list(operations_pb2.Command.DESCRIPTOR.oneofs_by_name["op"].fields)


class Recorder(Operations):
    """Operations that keep the commands instead of sending them."""

    def __init__(self):
        self.sent = []

    def _submit(self, command, options):
        self.sent.append((command, options))
        return command


@pytest.fixture
def ops():
    return Recorder()


def expected_parameters(field):
    """[(name, default)] from the field's python_signature, read independently."""
    info = field.GetOptions().Extensions[options_pb2.operation]
    if not info.python_signature:
        return [(f.name, None) for f in field.message_type.fields]
    args = ast.parse(f"def _({info.python_signature}): pass").body[0].args
    defaults = [ast.literal_eval(d) for d in args.defaults]
    names = [a.arg for a in args.args]
    padded = [inspect.Parameter.empty] * (len(names) - len(defaults)) + defaults
    return list(zip(names, padded))


# ------------------------------------------------------------------ methods

def test_the_catalog_lists_every_command_field():
    assert [op.method for op in catalog.operations()] == [f.name for f in COMMAND_FIELDS]
    for op, field in zip(catalog.operations(), COMMAND_FIELDS):
        info = field.GetOptions().Extensions[options_pb2.operation]
        assert op.name == info.name and op.message is field.message_type
        assert op.summary and op.description, op.name
        assert catalog.find_operation(op.name) is op
        assert catalog.find_operation(op.method) is op
    assert catalog.find_operation("remove-spurious").method == "remove_spurious"
    assert catalog.find_operation("no-such-op") is None
    assert catalog.find_operation("add-node").group == "node"
    assert catalog.find_operation("fix-external").needs_mesh


@pytest.mark.parametrize("field", COMMAND_FIELDS, ids=lambda f: f.name)
def test_every_command_field_has_a_method_with_its_signature(field):
    method = getattr(Operations, field.name)
    assert Document.__dict__.get(field.name) is None  # not shadowed
    assert Batch.__dict__.get(field.name) is None
    assert getattr(Document, field.name) is method
    params = list(inspect.signature(method).parameters.values())
    assert params[0].name == "self"
    assert params[-1].kind == inspect.Parameter.VAR_KEYWORD and params[-1].name == "options"
    named = [(p.name, p.default) for p in params[1:-1]
             if p.kind == inspect.Parameter.POSITIONAL_OR_KEYWORD]
    assert named == expected_parameters(field)
    # Every field of the message is a parameter (by keyword at least).
    names = {p.name for p in params}
    assert {f.name for f in field.message_type.fields} <= names


# The methods as they were written by hand before the descriptor: every name,
# positional order and default still holds (remove_spurious and smooth gained
# a trailing all=False). Parameters added since come after these, with
# defaults, so that earlier calls keep their meaning.
HAND_WRITTEN = {
    "add_node": "anchor=None, position=(0.0, 0.0, 0.0), radius=None",
    "move": "nodes, translation, keep_inside=False",
    "transform": "nodes, rotation=None, pivot=None, translation=(0.0, 0.0, 0.0)",
    "set_radius": "nodes, value, mode='set'",
    "midpoint": "a, b",
    "slide": "node, t",
    "remove": "nodes, policy='detach', transfer_to=None",
    "copy": "nodes, source",
    "paste": "destination, rotation=None",
    "merge": "a, b, position='midpoint'",
    "link": "a, b",
    "unlink": "a, b",
    "articulation": "nodes, on=True",
    "prune": "branch",
    "remove_branch": "branch, policy='merge_midpoint'",
    "remove_spurious": "branches=None, scale=None, branch=None, all=False",
    "resample": ("branch=None, count=None, spacing=None, percentage=None, all=False, "
                 "branches=None, smooth_curve=False"),
    "approximate": ("branch=None, method='douglas_peucker', tolerance=None, scale=None, "
                    "all=False, branches=None"),
    "smooth": "branches=None, iterations=None, strength=None, radii=False, branch=None, all=False",
    "cleanup_clusters": "scale=None",
    "fix_external": "epsilon=None",
    "recenter": ("method='iterative', nodes=None, rays=None, iterations=None, "
                 "z_score_limit=None, update_radii=None, protect_branching_zones=False"),
    "estimate_radii": "nodes=None",
    "pose": "node, rotation",
    "transform_all": "rotation=None, translation=(0.0, 0.0, 0.0), scale=None, pivot=None",
    "align_to_mesh": "",
}


# Operations and parameters added since, pinned the same way: the node
# annotations, and protect_types= at the end of every automatic operation.
ADDED_SINCE = {
    "set_type": "nodes, type",
    "tag": "nodes, tag",
    "untag": "nodes, tag",
    "lock": "nodes",
    "unlock": "nodes",
    "prune": "branch, protect_types=None",
    "remove_branch": "branch, policy='merge_midpoint', protect_types=None",
    "remove_spurious": "branches=None, scale=None, branch=None, all=False, protect_types=None",
    "resample": ("branch=None, count=None, spacing=None, percentage=None, all=False, "
                 "branches=None, smooth_curve=False, protect_types=None"),
    "approximate": ("branch=None, method='douglas_peucker', tolerance=None, scale=None, "
                    "all=False, branches=None, protect_types=None"),
    "smooth": ("branches=None, iterations=None, strength=None, radii=False, branch=None, "
               "all=False, protect_types=None"),
    "cleanup_clusters": "scale=None, protect_types=None",
    "fix_external": "epsilon=None, protect_types=None",
    "recenter": ("method='iterative', nodes=None, rays=None, iterations=None, "
                 "z_score_limit=None, update_radii=None, protect_branching_zones=False, "
                 "convergence=None, max_passes=None, protect_types=None"),
    "estimate_radii": "nodes=None, protect_types=None",
}

# Every automatic operation: those with a protect_types field.
PROTECTING = sorted(f.name for f in COMMAND_FIELDS
                    if "protect_types" in f.message_type.fields_by_name)


def test_the_automatic_operations_are_pinned():
    assert PROTECTING == sorted(n for n, s in ADDED_SINCE.items() if "protect_types" in s)


@pytest.mark.parametrize("name", sorted(set(HAND_WRITTEN) | set(ADDED_SINCE)))
def test_the_methods_keep_their_earlier_signatures(name):
    pinned = ADDED_SINCE.get(name, HAND_WRITTEN.get(name))
    if name in HAND_WRITTEN and name in ADDED_SINCE:  # the later pin extends the earlier
        assert ADDED_SINCE[name].startswith(HAND_WRITTEN[name]) or not HAND_WRITTEN[name]
    earlier = list(inspect.signature(eval(f"lambda self, {pinned}: 0")).parameters
                   .values())
    now = list(inspect.signature(getattr(Document, name)).parameters.values())
    assert now[-1].kind == inspect.Parameter.VAR_KEYWORD and now[-1].name == "options"
    assert [(p.name, p.kind, p.default) for p in now[:len(earlier)]] == \
        [(p.name, p.kind, p.default) for p in earlier]
    assert all(p.default is not inspect.Parameter.empty for p in now[len(earlier):-1])


@pytest.mark.parametrize("field", COMMAND_FIELDS, ids=lambda f: f.name)
def test_help_text_comes_from_the_proto_comments(field):
    op = catalog.find_operation(field.name)
    doc = " ".join(inspect.getdoc(getattr(Document, field.name)).split())

    def shown(text):  # the CLI's options (--policy) read as keywords (policy=)
        return all(piece.strip().lower() in doc.lower()
                   for piece in re.split(r"--[a-z-]+", text))

    assert doc.lower().startswith(re.split(r"--", op.summary)[0].lower())
    assert shown(op.summary) and shown(op.description)
    for p in op.params:
        assert f"{p.name}:" in doc
        assert shown(p.comment), p.name
    assert "**options:" in doc and "expected_revision" in doc
    assert not re.search(r"(?<![\w-])--[a-z]", doc)


def test_help_shows_parameters_and_their_docs():
    text = pydoc.render_doc(Document.resample, renderer=pydoc.plaintext)
    assert "resample(self, branch=None, count=None, spacing=None, percentage=None" in text
    flat = " ".join(text.split())
    assert "count: nodes per branch, ends included." in flat
    assert "Exactly one of count, spacing, percentage" in flat
    assert "branch: one branch" in flat
    text = " ".join(pydoc.render_doc(Document.merge, renderer=pydoc.plaintext).split())
    assert "'midpoint', 'keep_a'" in text
    text = " ".join(inspect.getdoc(Document.fix_external).split())
    assert "NO_MESH" in text
    text = " ".join(inspect.getdoc(Document.articulation).split())
    assert "(on=False clears the flag)" in text
    text = " ".join(inspect.getdoc(Document.remove).split())
    assert "transfer their links to transfer_to=" in text


# ------------------------------------------------------------------ conversions

def test_commands_built_from_python_values(ops):
    c = ops.add_node(1, (1, 2, 3), 0.5)
    assert c.add_node.anchor == 1 and c.add_node.radius == 0.5
    assert (c.add_node.position.x, c.add_node.position.y, c.add_node.position.z) == (1, 2, 3)
    c = ops.add_node()
    assert c.HasField("add_node") and not c.add_node.HasField("anchor")
    assert not c.add_node.HasField("radius")
    c = ops.move(3, (0, 1, 0))
    assert list(c.move.nodes) == [3] and c.move.translation.y == 1 and not c.move.keep_inside
    c = ops.transform([1, 2], ((0, 0, 1), 1.5))
    assert c.transform.rotation.axis_angle.angle == 1.5 and not c.transform.HasField("pivot")
    c = ops.transform([1], (1, 0, 0, 0))
    assert c.transform.rotation.quaternion.w == 1
    c = ops.transform([1], skeletonlab.AxisAngle((0, 1, 0), 0.5), (1, 1, 1))
    assert c.transform.rotation.axis_angle.axis.y == 1 and c.transform.pivot.z == 1
    c = ops.pose(9, skeletonlab.Quaternion(0, 1, 0, 0))
    assert c.pose.node == 9 and c.pose.rotation.quaternion.x == 1
    c = ops.set_radius([1, 2], 3, "scale")
    assert c.set_radius.mode == operations_pb2.SetRadiusOp.SCALE and c.set_radius.value == 3.0
    c = ops.articulation([4])
    assert c.articulation.on
    assert not ops.articulation([4], on=False).articulation.on
    c = ops.prune("2-1")
    assert (c.prune.branch.a, c.prune.branch.b) == (1, 2)
    c = ops.remove_spurious(branch=(5, 4), scale=2)
    assert [(b.a, b.b) for b in c.remove_spurious.branches] == [(4, 5)]
    c = ops.smooth(branches=[(1, 2), "4-5"], iterations=2.0, radii=True)
    assert len(c.smooth.branches) == 2 and c.smooth.iterations == 2 and c.smooth.radii
    c = ops.resample(branch=(3, 2), count=8)
    assert c.resample.WhichOneof("target") == "count" and c.resample.count == 8
    c = ops.resample(all=True, spacing=0.5)
    assert c.resample.WhichOneof("target") == "spacing"
    c = ops.recenter(update_radii=False)
    assert c.recenter.HasField("update_radii") and not c.recenter.update_radii
    assert c.recenter.method == operations_pb2.RecenterOp.ITERATIVE
    assert not ops.recenter().recenter.HasField("update_radii")
    c = ops.remove([0], policy="transfer", transfer_to=1)
    assert c.remove.policy == operations_pb2.RemoveOp.TRANSFER and c.remove.transfer_to == 1
    c = ops.align_to_mesh()
    assert c.WhichOneof("op") == "align_to_mesh"


def test_positional_and_keyword_calls_build_the_same_command(ops):
    assert ops.set_radius([1], 2.0, "add") == ops.set_radius(mode="add", value=2.0, nodes=1)
    assert ops.merge(1, 2, "keep_a") == ops.merge(b=2, a=1, position="KEEP-A")


@pytest.mark.parametrize("call", [
    lambda o: o.move([3], (0, 1)),                       # a vector of 2
    lambda o: o.move(["3"], (0, 0, 1)),                  # a node id as a string
    lambda o: o.move([3.5], (0, 0, 1)),
    lambda o: o.move([-1], (0, 0, 1)),
    lambda o: o.add_node(anchor="one"),
    lambda o: o.add_node(radius="big"),
    lambda o: o.set_radius([1], "x"),
    lambda o: o.set_radius([1], 1.0, mode="bogus"),
    lambda o: o.slide(2, True),                          # a bool is no number
    lambda o: o.articulation([1], on="no"),
    lambda o: o.move([3], (0, 0, 1), keep_inside="yes"),
    lambda o: o.transform([1], rotation="quarter turn"),
    lambda o: o.transform([1], rotation=((0, 0, 1), "half")),
    lambda o: o.remove_branch("4-5-6"),
    lambda o: o.prune((1, 2, 3)),
    lambda o: o.remove_spurious(branches=[1, 2]),
    lambda o: o.resample(all=True, count=3.5),
    lambda o: o.resample(all=True, count=-1),
    lambda o: o.resample(all=True, count="8"),
    lambda o: o.smooth(iterations=2.5),
    lambda o: o.recenter(rays="many"),
    lambda o: o.recenter(update_radii="no"),
], ids=lambda c: None)
def test_bad_types_give_bad_parameter(ops, call):
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        call(ops)
    assert info.value.reason == "BAD_PARAMETER"
    assert ops.sent == []


def test_required_parameters(ops):
    for call, needle in ((lambda: ops.set_radius([1], None), "value="),
                         (lambda: ops.move(None, (0, 0, 1)), "nodes="),
                         (lambda: ops.move([], (0, 0, 1)), "nodes="),
                         (lambda: ops.pose(3, None), "rotation="),
                         (lambda: ops.prune(None), "branch="),
                         (lambda: ops.add_node(position=None), "position=")):
        with pytest.raises(skeletonlab.InvalidArgument, match=needle) as info:
            call()
        assert info.value.reason == "BAD_PARAMETER"
    with pytest.raises(TypeError):
        ops.midpoint(1)  # a positional parameter without a default
    assert ops.sent == []


def test_a_oneof_needs_exactly_one_member(ops):
    with pytest.raises(skeletonlab.InvalidArgument, match="exactly one of count=, spacing=, "
                                                          "percentage=; got count= and spacing="):
        ops.resample(all=True, count=3, spacing=1.0)
    with pytest.raises(skeletonlab.InvalidArgument, match="exactly one of count="):
        ops.resample(all=True)
    with pytest.raises(skeletonlab.InvalidArgument):
        ops.resample(all=True, count=3, spacing=1.0, percentage=50)
    assert ops.sent == []


def test_needs_one_of_groups(ops):
    with pytest.raises(skeletonlab.InvalidArgument, match=r"branches= \(or branch=\) or all="):
        ops.resample(count=3)
    with pytest.raises(skeletonlab.InvalidArgument, match="rotation=, translation= or scale="):
        ops.transform_all(translation=None)
    with pytest.raises(skeletonlab.InvalidArgument, match="rotation= or translation="):
        ops.transform([1], translation=None)
    ops.approximate(branch=(1, 2))
    ops.transform_all(scale=2.0, translation=None)
    assert len(ops.sent) == 2


def test_branch_and_branches_are_exclusive(ops):
    with pytest.raises(skeletonlab.InvalidArgument, match="give branch= or branches=, not both"):
        ops.resample(branch=(1, 2), branches=[(4, 5)], count=3)
    assert ops.sent == []


def test_the_cross_field_check_of_remove(ops):
    with pytest.raises(skeletonlab.InvalidArgument, match="transfer_to=") as info:
        ops.remove([0], policy="transfer")
    assert info.value.reason == "BAD_PARAMETER"


def test_command_by_kebab_or_snake_name(ops):
    assert ops.command("remove-spurious", scale=2) == ops.command("remove_spurious", scale=2)
    assert ops.command("set-radius", nodes=1, value=0.5).set_radius.value == 0.5
    ops.command("add_node", position=(1, 1, 1), validate_only=True)
    assert ops.sent[-1][1] == {"validate_only": True}
    c = ops.command("resample", **{"branch": "1-2", "count": 4, "smooth-curve": True})
    assert c.resample.smooth_curve
    with pytest.raises(skeletonlab.InvalidArgument, match="given twice"):
        ops.command("resample", **{"all": True, "count": 4, "smooth-curve": True,
                                   "smooth_curve": False})
    for bad in ("no-such-op", "command", "_submit"):
        with pytest.raises(skeletonlab.InvalidArgument, match="unknown operation"):
            ops.command(bad)


def test_annotation_commands_from_python_values(ops):
    c = ops.set_type([1, 2], "soma")
    assert list(c.set_type.nodes) == [1, 2] and c.set_type.type == types_pb2.SOMA
    for name in ("basal_dendrite", "basal-dendrite", "BASAL_DENDRITE", " Basal Dendrite "):
        assert ops.set_type(3, name).set_type.type == types_pb2.BASAL_DENDRITE
    assert ops.set_type(3, "undefined").set_type.type == 0
    assert ops.set_type(3, 7).set_type.type == 7  # custom types have no name
    assert ops.set_type(nodes=[4], type=2) == ops.set_type([4], "axon")
    c = ops.tag([5], "ends")
    assert list(c.tag.nodes) == [5] and c.tag.tag == "ends"
    assert ops.untag(5, "ends").untag.tag == "ends"
    assert list(ops.lock([1, 2]).lock.nodes) == [1, 2]
    assert list(ops.unlock(3).unlock.nodes) == [3]
    assert ops.command("set-type", nodes=[1], type="soma").set_type.type == 1


def test_protect_types_values(ops):
    # None: unset, the server's default (somas).
    assert not ops.prune("1-2").prune.HasField("protect_types")
    assert not ops.smooth(all=True, protect_types=None).smooth.HasField("protect_types")
    # [] / () / "none": set and empty, locked nodes only.
    for none in ([], (), "none", "NONE"):
        c = ops.smooth(all=True, protect_types=none)
        assert c.smooth.HasField("protect_types") and list(c.smooth.protect_types.types) == []
    c = ops.resample(all=True, count=4, protect_types=[1, "axon", "basal-dendrite", 9])
    assert list(c.resample.protect_types.types) == [1, 2, 3, 9]
    assert list(ops.fix_external(protect_types="soma").fix_external.protect_types.types) == [1]
    assert list(ops.estimate_radii(protect_types=2).estimate_radii.protect_types.types) == [2]
    c = ops.cleanup_clusters(protect_types=types_pb2.TypeSet(types=[4]))
    assert list(c.cleanup_clusters.protect_types.types) == [4]
    c = ops.command("remove-spurious", **{"protect-types": ["soma"]})
    assert list(c.remove_spurious.protect_types.types) == [1]
    c = ops.recenter(protect_types=[])
    assert c.recenter.HasField("protect_types")


@pytest.mark.parametrize("call", [
    lambda o: o.set_type([1], "tentacle"),
    lambda o: o.set_type([1], -1),
    lambda o: o.set_type([1], 2 ** 32),
    lambda o: o.set_type([1], 1.5),
    lambda o: o.set_type([1], True),
    lambda o: o.set_type([], "soma"),
    lambda o: o.tag([1], None),
    lambda o: o.tag([1], 5),
    lambda o: o.lock(None),
    lambda o: o.smooth(all=True, protect_types=["tentacle"]),
    lambda o: o.smooth(all=True, protect_types=[1.5]),
    lambda o: o.prune("1-2", protect_types=-1),
], ids=lambda c: None)
def test_bad_annotation_values_give_bad_parameter(ops, call):
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        call(ops)
    assert info.value.reason == "BAD_PARAMETER"
    assert ops.sent == []


def test_help_names_the_node_types():
    text = " ".join(inspect.getdoc(Document.set_type).split())
    for name in ("'soma' (1)", "'basal_dendrite' (3)", "'undefined' (0)"):
        assert name in text, text
    text = " ".join(inspect.getdoc(Document.smooth).split())
    assert "protect_types:" in text and "'soma'" in text and "[] for none" in text


def test_node_values():
    n = skeletonlab.Node(4, (1, 2, 3), 0.5)
    assert (n.type, n.tags, n.locked, n.degree, n.kind) == (0, (), False, None, None)
    assert n.type_name == "undefined"
    assert skeletonlab.Node(4, (1, 2, 3), 0.5, type=1).type_name == "soma"
    assert skeletonlab.Node(4, (1, 2, 3), 0.5, type=7).type_name == ""
    kinds = [skeletonlab.Node(1, (0, 0, 0), 1.0, degree=d).kind for d in range(5)]
    assert kinds == ["isolated", "leaf", "joint", "branching", "branching"]
    # The degree is derived: it takes no part in == and hash.
    a = skeletonlab.Node(1, (0, 0, 0), 1.0, False, 2, ("x",), True, 3)
    b = skeletonlab.Node(1, (0, 0, 0), 1.0, False, 2, ("x",), True)
    assert a == b and not (a != b) and hash(a) == hash(b) and {a: 1}[b] == 1
    assert a != b._replace(locked=False) and a != b._replace(tags=())
    assert a != b._replace(type=3)
    # The fields keep their order; the new ones come after articulation.
    assert skeletonlab.Node._fields == ("id", "position", "radius", "articulation", "type",
                                        "tags", "locked", "degree")
    assert skeletonlab.NODE_TYPES == {"undefined": 0, "soma": 1, "axon": 2,
                                      "basal_dendrite": 3, "apical_dendrite": 4,
                                      "fork_point": 5, "end_point": 6}


def test_nodes_to_proto_carry_annotations():
    from skeletonlab.model import node_from_proto, node_to_proto
    out = types_pb2.Node()
    node_to_proto((3, (1, 2, 3), 0.5, False, "axon", ["b", "a", "b"], True), out)
    assert (out.type, list(out.tags), out.locked) == (2, ["a", "b"], True)
    out = types_pb2.Node()
    node_to_proto({"id": 3, "position": (0, 0, 0), "type": 1, "tags": ["t"]}, out)
    assert (out.type, list(out.tags), out.locked) == (1, ["t"], False)
    back = node_from_proto(out, 2)
    assert back.tags == ("t",) and back.degree == 2 and back.kind == "joint"
    with pytest.raises(skeletonlab.InvalidArgument):
        node_to_proto((3, (0, 0, 0), 0.5, False, 0, "not-a-list"), types_pb2.Node())


def test_reports_documents_and_checks_carry_the_new_fields():
    from skeletonlab._proto.v1 import editing_pb2
    r = editing_pb2.ApplyCommandsResponse(revision=3, committed=True)
    r.reports.add(op="smooth", kept=[4, 2])
    r.reports.add(op="resample", kept=[2, 7])
    result = skeletonlab.OpResult.from_proto(r)
    assert result.reports[0].kept == [4, 2] and result.kept == [4, 2, 7]
    assert skeletonlab.Report("move", "", [], [], {}).kept == []  # the old arguments still do
    d = documents_pb2.Document(id="d", locked=2)
    d.types[1] = 1
    d.types[0] = 30
    d.tags["ends"] = 3
    info = skeletonlab.DocumentInfo.from_proto(d)
    assert info.types == {0: 30, 1: 1} and list(info.types) == [0, 1]
    assert info.tags == {"ends": 3} and info.locked == 2
    c = editing_pb2.CheckReport(typed=True, somas=[5], components_without_soma=[9],
                                components_with_several_somas=[])
    check = skeletonlab.CheckReport.from_proto(c)
    assert check.typed and check.somas == [5] and check.components_without_soma == [9]
    assert check.components_with_several_somas == []


# ------------------------------------------------------------------ enums and formats

def test_enum_names_come_from_the_descriptor():
    assert catalog.enum_names(operations_pb2.SetRadiusOp.Mode) == ["set", "scale", "add"]
    assert catalog.enum_names(operations_pb2.MergeOp.Position, "-") == ["midpoint", "keep-a"]
    assert catalog.enum_names(types_pb2.NodeKind) == ["isolated", "leaf", "joint", "branching",
                                                      "articulation"]
    keep_a = operations_pb2.MergeOp.KEEP_A
    for name in ("keep_a", "keep-a", "KEEP_A", "Keep-A", " keep a "):
        assert enum_value(operations_pb2.MergeOp.Position, name, "position") == keep_a
    assert enum_value(types_pb2.NodeKind, "leaf", "kind") == types_pb2.NODE_KIND_LEAF
    assert enum_value(types_pb2.NodeKind, "NODE_KIND_JOINT", "kind") == types_pb2.NODE_KIND_JOINT
    assert enum_value(operations_pb2.RemoveOp.BranchingPolicy, None, "policy") == 0
    with pytest.raises(skeletonlab.InvalidArgument, match="policy is one of detach, transfer"):
        enum_value(operations_pb2.RemoveOp.BranchingPolicy, "branching_policy_unspecified",
                   "policy")
    assert catalog.enum_name(types_pb2.NodeKind, types_pb2.NODE_KIND_BRANCHING) == "branching"
    assert catalog.enum_name(operations_pb2.RemoveBranchOp.InternalPolicy,
                             operations_pb2.RemoveBranchOp.KEEP_START, "-") == "keep-start"


def test_comments_are_read_by_full_name():
    assert catalog.comment("skeletonlab.v1.ResampleOp.count") == "nodes per branch, ends included"
    assert catalog.comment("skeletonlab.v1.SkeletonFormat.SKEL") == "Livesu .skel"
    assert catalog.comment("skeletonlab.v1.NoSuchThing") == ""


def test_formats_come_from_format_info():
    enum = documents_pb2.SkeletonFormat.DESCRIPTOR
    named = [v for v in enum.values if v.number != 0]
    assert [f.number for f in catalog.formats()] == [v.number for v in named]
    assert list(skeletonlab.FORMATS) == ["skel", "cg", "cgr", "cskel", "polylines", "swc",
                                         "obj", "json"]
    for f in catalog.formats():
        info = enum.values_by_number[f.number].GetOptions().Extensions[options_pb2.format]
        assert f.name == info.name and list(f.extensions) == list(info.extensions)
        assert skeletonlab.FORMATS[f.name] == f.number
        assert format_name(f.number) == f.name
        assert format_value(f.name.upper()) == f.number
        for ext in f.extensions:
            assert format_value(None, "dir/File" + ext.upper()) == f.number
    assert format_value(None, "a.polylines.txt") == documents_pb2.POLYLINES
    assert format_value(None, "a.cgal") == documents_pb2.POLYLINES
    assert format_value(".swc") == documents_pb2.SWC
    assert format_value(None, "notes.txt") == documents_pb2.SKELETON_FORMAT_UNSPECIFIED
    assert format_name(0) == ""
    with pytest.raises(skeletonlab.InvalidArgument, match="names no skeleton format"):
        format_value(None, "notes.txt", required=True)
    with pytest.raises(skeletonlab.InvalidArgument, match="one of skel, cg, cgr"):
        format_value("stl")


# ------------------------------------------------------------------ against the server

def test_generated_methods_against_the_server(star):
    r = star.merge(1, 4, "keep-a")
    assert r.committed and close(star.nodes[1].position, (1, 0, 0))
    assert 4 not in star.nodes
    r = star.command("remove-branch", branch="7-8", policy="merge_midpoint")
    assert r.committed
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        star.resample(all=True, count=3, percentage=50)
    assert info.value.reason == "BAD_PARAMETER"
    with star.batch() as b:
        b.smooth(all=True, iterations=1)
        b.resample(all=True, percentage=100)
    assert b.result.committed and [x.op for x in b.result.reports] == ["smooth", "resample"]
    expect_replica_matches_server(star)


def test_select_by_kind_names_the_kinds(star):
    assert sorted(star.select(kind="LEAF").nodes) == [3, 6, 9]
    with pytest.raises(skeletonlab.InvalidArgument,
                       match="kind is one of isolated, leaf, joint, branching, articulation"):
        star.select(kind="tentacle")


def close(p, q, tol=1e-9):
    return all(abs(a - b) <= tol for a, b in zip(p, q))
