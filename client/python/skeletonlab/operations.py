"""One method per editing operation (SPEC section 3).

:class:`Operations` is shared by :class:`~skeletonlab.Document` (each call is
one revision and one undo step) and :class:`~skeletonlab.document.Batch`
(calls are collected and committed together).  Parameter names are the API's
(``proto/skeletonlab/v1/operations.proto``); a parameter left at ``None``
takes the server's documented default, and tolerances default to values
relative to the skeleton's size or radii.

Conventions:

* node ids are ints; ``nodes`` takes a list (or a single id);
* a branch is named by any one of its links: ``(a, b)``, ``[a, b]`` or
  ``"a-b"``; ``branches`` takes a list of them, ``branch`` a single one;
* vectors are any 3-sequence ``(x, y, z)`` in model units;
* rotations are ``(axis, angle)`` (radians), ``(w, x, y, z)``, or
  :class:`~skeletonlab.AxisAngle` / :class:`~skeletonlab.Quaternion`;
* enum choices are case-insensitive names (``policy="transfer"``,
  ``method="sqem"``, ``mode="scale"``).

Every method also takes the keyword-only options of :meth:`Document.apply`
(``expected_revision``, ``request_id``, ``validate_only``, ``merge_key``,
``progress``, ``timeout``) when called on a document, and returns an
:class:`~skeletonlab.OpResult` (revision, delta, report).  Inside a batch they
return ``None``; the batch's ``result`` holds the outcome.
"""

from skeletonlab._proto.v1 import operations_pb2 as ops_pb2
from skeletonlab.errors import bad_parameter
from skeletonlab.model import (enum_value, link_to_proto, node_id, node_ids,
                               rotation_to_proto, vec3_to_proto)

__all__ = ["Operations"]


def _branches(branch, branches, out, what="branches"):
    if branch is not None and branches is not None:
        raise bad_parameter("give branch= or branches=, not both")
    if branch is not None:
        branches = [branch]
    for b in branches or ():
        link_to_proto(b, out.add(), "a branch")


def _command(field):
    """A Command with operation `field` set (even when all its parameters
    keep their defaults), and that operation's message."""
    c = ops_pb2.Command()
    op = getattr(c, field)
    op.SetInParent()
    return c, op


def _optional(msg, field, value, cast=float):
    if value is not None:
        try:
            setattr(msg, field, cast(value))
        except (TypeError, ValueError):
            raise bad_parameter(f"{field} must be a number, got {value!r}") from None


class Operations:
    """The editing operations. Subclasses provide ``_submit(command, options)``."""

    def _submit(self, command, options):  # pragma: no cover - abstract
        raise NotImplementedError

    # -------------------------------------------------------- node mode 3.1

    def add_node(self, anchor=None, position=(0.0, 0.0, 0.0), radius=None, **options):
        """Adds a node at `position` linked to `anchor` (radius: default the
        anchor's). Without an anchor only in an empty document
        (FailedPrecondition NOT_EMPTY). The new id is ``result.added[0]``."""
        c, _ = _command("add_node")
        op = c.add_node
        if anchor is not None:
            op.anchor = node_id(anchor)
        vec3_to_proto(position, op.position, "position")
        _optional(op, "radius", radius)
        return self._submit(c, options)

    def move(self, nodes, translation, keep_inside=False, **options):
        """Translates `nodes` by `translation`. With `keep_inside`, refused
        (FailedPrecondition WOULD_LEAVE_MESH) if a node would leave the
        document's closed mesh. Use the same ``merge_key`` for the steps of a
        drag to make them one undo step."""
        c, _ = _command("move")
        c.move.nodes.extend(node_ids(nodes))
        vec3_to_proto(translation, c.move.translation, "translation")
        c.move.keep_inside = bool(keep_inside)
        return self._submit(c, options)

    def transform(self, nodes, rotation=None, pivot=None, translation=(0.0, 0.0, 0.0),
                  **options):
        """Rigid motion of `nodes`: rotate about `pivot` (default: their
        centroid), then translate."""
        c, _ = _command("transform")
        op = c.transform
        op.nodes.extend(node_ids(nodes))
        if rotation is not None:
            rotation_to_proto(rotation, op.rotation)
        if pivot is not None:
            vec3_to_proto(pivot, op.pivot, "pivot")
        vec3_to_proto(translation, op.translation, "translation")
        return self._submit(c, options)

    def set_radius(self, nodes, value, mode="set", **options):
        """Sets (mode "set"), multiplies ("scale") or adds to ("add") the
        radii of `nodes`. The result must be finite and >= 0 (InvalidArgument)."""
        c, _ = _command("set_radius")
        op = c.set_radius
        op.nodes.extend(node_ids(nodes))
        op.mode = enum_value(ops_pb2.SetRadiusOp.Mode, mode, "mode")
        _optional(op, "value", value)
        return self._submit(c, options)

    def midpoint(self, a, b, **options):
        """Inserts a node at the midpoint of linked nodes `a` and `b` (radius
        the mean), replacing a-b by a-m, m-b (FailedPrecondition NOT_LINKED)."""
        c, _ = _command("midpoint")
        c.midpoint.a, c.midpoint.b = node_id(a), node_id(b)
        return self._submit(c, options)

    def slide(self, node, t, **options):
        """Moves joint `node` along the segment between its neighbours;
        t in [0, 1], 0 at the neighbour with the smaller id."""
        c, _ = _command("slide")
        c.slide.node = node_id(node)
        _optional(c.slide, "t", t)
        return self._submit(c, options)

    def remove(self, nodes, policy="detach", transfer_to=None, **options):
        """Removes `nodes` one after the other, atomically. A leaf goes; a
        joint goes and its neighbours are linked; a branching node with
        policy "detach" loses its links and its leaf-ending branches (refused
        with FailedPrecondition WOULD_SPLIT if the rest would split), with
        "transfer" its links move to neighbour `transfer_to`."""
        c, _ = _command("remove")
        op = c.remove
        op.nodes.extend(node_ids(nodes))
        op.policy = enum_value(ops_pb2.RemoveOp.BranchingPolicy, policy, "policy")
        if transfer_to is not None:
            op.transfer_to = node_id(transfer_to)
        elif op.policy == ops_pb2.RemoveOp.TRANSFER:
            raise bad_parameter('policy "transfer" needs transfer_to= (a neighbour)')
        return self._submit(c, options)

    def copy(self, nodes, source, **options):
        """Copies the subgraph induced by `nodes` (connected) into the
        caller's clipboard (per user, across documents); `source` is the node
        that will land on the paste destination. Changes no document."""
        c, _ = _command("copy")
        c.copy.nodes.extend(node_ids(nodes))
        c.copy.source = node_id(source)
        return self._submit(c, options)

    def paste(self, destination, rotation=None, **options):
        """Inserts the clipboard with new ids, its source merged into
        `destination`, optionally rotated about it
        (FailedPrecondition EMPTY_CLIPBOARD)."""
        c, _ = _command("paste")
        c.paste.destination = node_id(destination)
        if rotation is not None:
            rotation_to_proto(rotation, c.paste.rotation)
        return self._submit(c, options)

    def merge(self, a, b, position="midpoint", **options):
        """Merges unlinked node `b` into `a` (position "midpoint" or
        "keep_a"); `a` inherits `b`'s links."""
        c, _ = _command("merge")
        c.merge.a, c.merge.b = node_id(a), node_id(b)
        c.merge.position = enum_value(ops_pb2.MergeOp.Position, position, "position")
        return self._submit(c, options)

    def link(self, a, b, **options):
        """Links distinct, unlinked nodes `a` and `b`."""
        c, _ = _command("link")
        c.link.a, c.link.b = node_id(a), node_id(b)
        return self._submit(c, options)

    def unlink(self, a, b, **options):
        """Deletes link a-b (FailedPrecondition WOULD_SPLIT if that would
        increase the number of components)."""
        c, _ = _command("unlink")
        c.unlink.a, c.unlink.b = node_id(a), node_id(b)
        return self._submit(c, options)

    def articulation(self, nodes, on=True, **options):
        """Sets (on) or clears the articulation flag of `nodes`; setting it
        needs joints (FailedPrecondition NOT_A_JOINT naming the others)."""
        c, _ = _command("articulation")
        c.articulation.nodes.extend(node_ids(nodes))
        c.articulation.on = bool(on)
        return self._submit(c, options)

    # -------------------------------------------------------- branch mode 3.2

    def prune(self, branch, **options):
        """Removes the leaf of leaf-ending `branch`; the next node becomes the leaf."""
        c, _ = _command("prune")
        link_to_proto(branch, c.prune.branch)
        return self._submit(c, options)

    def remove_branch(self, branch, policy="merge_midpoint", **options):
        """Removes `branch`: leaf-ending, all its nodes but the branching end;
        internal, its interior nodes, the ends merged per `policy`
        ("merge_midpoint", "keep_start", "keep_end"); looping, its interior."""
        c, _ = _command("remove_branch")
        link_to_proto(branch, c.remove_branch.branch)
        c.remove_branch.policy = enum_value(ops_pb2.RemoveBranchOp.InternalPolicy, policy,
                                            "policy")
        return self._submit(c, options)

    def remove_spurious(self, branches=None, scale=None, branch=None, **options):
        """Removes every branch (of `branches`, default all) whose end balls
        intersect (distance < scale x (r1 + r2), scale default 1.0), shortest
        first, until none is left; ``result.report.branches`` lists them."""
        c, _ = _command("remove_spurious")
        _branches(branch, branches, c.remove_spurious.branches)
        _optional(c.remove_spurious, "scale", scale)
        return self._submit(c, options)

    def resample(self, branch=None, count=None, spacing=None, percentage=None, all=False,
                 branches=None, smooth_curve=False, **options):
        """Arc-length resampling of `branch` (or `branches`, or all=True for
        every branch) to `count` nodes per branch (ends included), or a
        `spacing` in model units, or a `percentage` of the current count.
        Ends and articulations keep position and radius; `smooth_curve`
        samples a smooth curve through the nodes."""
        c, _ = _command("resample")
        op = c.resample
        _branches(branch, branches, op.branches)
        op.all = bool(all)
        given = [n for n, v in (("count", count), ("spacing", spacing),
                                ("percentage", percentage)) if v is not None]
        if len(given) != 1:
            raise bad_parameter("resample needs exactly one of count=, spacing=, percentage=")
        if count is not None:
            if isinstance(count, bool) or int(count) != count or count < 0:
                raise bad_parameter(f"count is a node count, got {count!r}")
            op.count = int(count)
        _optional(op, "spacing", spacing)
        _optional(op, "percentage", percentage)
        op.smooth_curve = bool(smooth_curve)
        return self._submit(c, options)

    def approximate(self, branch=None, method="douglas_peucker", tolerance=None, scale=None,
                    all=False, branches=None, **options):
        """Keeps a subset of each branch's nodes (ends and articulations
        always): method "douglas_peucker" (`tolerance` in model units, default
        relative to the radii) or "radius_distance" (drop a node closer than
        `scale` x the sum of radii to the last kept one, default 1.0)."""
        c, _ = _command("approximate")
        op = c.approximate
        _branches(branch, branches, op.branches)
        op.all = bool(all)
        op.method = enum_value(ops_pb2.ApproximateOp.Method, method, "method")
        _optional(op, "tolerance", tolerance)
        _optional(op, "scale", scale)
        return self._submit(c, options)

    def smooth(self, branches=None, iterations=None, strength=None, radii=False, branch=None,
               **options):
        """Laplacian smoothing of joint positions (and radii with `radii`) of
        `branches` (default all): `iterations` (default 1), `strength` in
        (0, 1] (default 0.5); ends and articulations stay."""
        c, _ = _command("smooth")
        op = c.smooth
        _branches(branch, branches, op.branches)
        _optional(op, "iterations", iterations, int)
        _optional(op, "strength", strength)
        op.radii = bool(radii)
        return self._submit(c, options)

    def cleanup_clusters(self, scale=None, **options):
        """Thins nodes crowded around branching nodes (distance below scale x
        the sum of radii, default 0.85)."""
        c, _ = _command("cleanup_clusters")
        _optional(c.cleanup_clusters, "scale", scale)
        return self._submit(c, options)

    # -------------------------------------------------------- with the mesh 3.3

    def fix_external(self, epsilon=None, **options):
        """Moves every node outside the document's mesh inside, along the
        closest face's normal by its distance + `epsilon` (model units,
        default 1e-3 x the mesh's bounding-box diagonal). FailedPrecondition
        NO_MESH without a (closed) mesh."""
        c, _ = _command("fix_external")
        _optional(c.fix_external, "epsilon", epsilon)
        return self._submit(c, options)

    def recenter(self, method="iterative", nodes=None, rays=None, iterations=None,
                 z_score_limit=None, update_radii=None, protect_branching_zones=False,
                 **options):
        """Moves nodes (default all) to the centre of the mesh's local
        cross-section: method "iterative" (`rays` default 16, `iterations`
        default 1), "ellipse_fit", "sqem" (`z_score_limit` default 1.96) or
        "cutting_plane"; `update_radii` default True. Nodes without an answer
        stay and are listed in ``result.report.nodes``. Pass ``progress=`` to
        receive progress events on large meshes."""
        c, _ = _command("recenter")
        op = c.recenter
        op.method = enum_value(ops_pb2.RecenterOp.Method, method, "method")
        op.nodes.extend(node_ids(nodes))
        _optional(op, "rays", rays, int)
        _optional(op, "iterations", iterations, int)
        _optional(op, "z_score_limit", z_score_limit)
        _optional(op, "update_radii", update_radii, bool)
        op.protect_branching_zones = bool(protect_branching_zones)
        return self._submit(c, options)

    def estimate_radii(self, nodes=None, **options):
        """Sets the radius of `nodes` (default all) to the distance to the
        closest point of the document's mesh."""
        c, _ = _command("estimate_radii")
        c.estimate_radii.nodes.extend(node_ids(nodes))
        return self._submit(c, options)

    def pose(self, node, rotation, **options):
        """Rotates the part of a leaf-ending branch beyond the pivot (the
        nearest articulation between `node` and the branching end, else the
        branching end) about it. `node` is an articulation or a leaf."""
        c, _ = _command("pose")
        c.pose.node = node_id(node)
        rotation_to_proto(rotation, c.pose.rotation)
        return self._submit(c, options)

    def transform_all(self, rotation=None, translation=(0.0, 0.0, 0.0), scale=None, pivot=None,
                      **options):
        """Moves the whole skeleton: scale (uniform, > 0, default 1) and
        rotate about `pivot` (default the centroid), then translate."""
        c, _ = _command("transform_all")
        op = c.transform_all
        if rotation is not None:
            rotation_to_proto(rotation, op.rotation)
        vec3_to_proto(translation, op.translation, "translation")
        _optional(op, "scale", scale)
        if pivot is not None:
            vec3_to_proto(pivot, op.pivot, "pivot")
        return self._submit(c, options)

    def align_to_mesh(self, **options):
        """Matches centroid, principal axes and extent of the skeleton to the
        document's mesh (a starting point for manual alignment)."""
        c, _ = _command("align_to_mesh")
        return self._submit(c, options)

    def command(self, op_name, **params):
        """Runs an operation by its SPEC name ("remove-spurious") or method
        name ("remove_spurious") with keyword parameters, as in a recipe."""
        name = str(op_name).strip().replace("-", "_")
        method = getattr(Operations, name, None)
        if name.startswith("_") or name == "command" or not callable(method):
            raise bad_parameter(f"unknown operation {op_name!r}")
        return method(self, **params)
