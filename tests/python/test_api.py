"""The skeletonlab Python API against a real server: documents, every
operation method (with the replica checked afterwards), batches, undo and
redo, options of a command, selection, comments, files, history, errors."""

import math
import os

import pytest

import skeletonlab
from conftest import (chain_nodes, close_to, data_path, expect_replica_matches_server,
                      star_nodes)


# ------------------------------------------------------------------ documents

def test_connect_uses_environment_and_reports_health(server, monkeypatch):
    monkeypatch.setenv("SKELETONLAB_SERVER", server.address)
    with skeletonlab.connect() as c:
        assert c.address == server.address
        assert c.health() == "SERVING"


def test_connect_to_nothing_raises_unavailable():
    with skeletonlab.connect("127.0.0.1:1") as c:
        with pytest.raises(skeletonlab.Unavailable) as info:
            c.documents()
    assert isinstance(info.value, ConnectionError)
    assert info.value.code == "UNAVAILABLE"


def test_create_list_open(client, star):
    assert star.name == "star"
    assert star.revision == 0
    assert len(star.nodes) == 10 and len(star.links) == 9
    assert star.nodes[3] == skeletonlab.Node(3, skeletonlab.Vec3(3.0, 0.0, 0.0), 0.1, False)
    assert (0, 1) in star.links and (1, 0) in star.links
    listed = {d.id: d for d in client.documents()}
    assert listed[star.id].nodes == 10 and listed[star.id].name == "star"
    with client.open(star.id) as again:
        assert dict(again.nodes) == dict(star.nodes)
        assert set(again.links) == set(star.links)
    info = star.info()
    assert (info.components, info.branches, info.loops) == (1, 3, 0)
    assert info.kinds.branching == 1 and info.kinds.leaf == 3 and info.kinds.joint == 6


def test_open_unknown_document_raises_not_found(client):
    with pytest.raises(skeletonlab.NotFound) as info:
        client.open("no-such-document")
    assert isinstance(info.value, LookupError)
    assert info.value.code == "NOT_FOUND"
    assert info.value.message


def test_rename_and_delete(client):
    doc = client.create("before")
    assert doc.rename("after").name == "after"
    assert client.open(doc.id, live=False).name == "after"
    doc.delete()
    with pytest.raises(skeletonlab.NotFound):
        client.open(doc.id)


def test_empty_document_add_node_without_anchor(client):
    doc = client.create("empty")
    r = doc.add_node(position=(1, 2, 3), radius=0.5)
    assert r.revision == 1 and len(r.added) == 1
    assert doc.nodes[r.added[0]].position == (1.0, 2.0, 3.0)
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        doc.add_node(position=(0, 0, 0))
    assert info.value.reason == "NOT_EMPTY"
    expect_replica_matches_server(doc)


# ------------------------------------------------------------------ node mode

def test_add_node(star):
    r = star.add_node(anchor=3, position=(4, 0, 0))
    assert r.added == [10] and r.committed and r.revision == 1
    assert star.revision == 1
    assert star.nodes[10].position == (4.0, 0.0, 0.0)
    assert star.nodes[10].radius == pytest.approx(0.1)  # the anchor's
    assert (3, 10) in star.links
    assert r.report.op == "add-node"
    expect_replica_matches_server(star)


def test_move(star):
    r = star.move(nodes=[3], translation=(0, 0, 1))
    assert r.changed == [3]
    assert star.nodes[3].position == (3.0, 0.0, 1.0)
    before, after = r.delta.changed_nodes[0]
    assert before.position == (3.0, 0.0, 0.0) and after.position == (3.0, 0.0, 1.0)
    expect_replica_matches_server(star)


def test_transform(star):
    star.transform(nodes=[1, 2, 3], rotation=((0, 0, 1), math.pi / 2), pivot=(0, 0, 0),
                   translation=(0, 0, 1))
    assert close_to(star.nodes[3].position, (0, 3, 1))
    assert close_to(star.nodes[1].position, (0, 1, 1))
    star.transform(nodes=[4], rotation=skeletonlab.Quaternion(1, 0, 0, 0), translation=(1, 0, 0))
    assert close_to(star.nodes[4].position, (1, 1, 0))
    expect_replica_matches_server(star)


def test_set_radius(star):
    star.set_radius(nodes=[1, 2], value=3.0, mode="scale")
    assert star.nodes[1].radius == pytest.approx(0.3)
    star.set_radius(nodes=[1], value=0.5)
    assert star.nodes[1].radius == pytest.approx(0.5)
    star.set_radius(nodes=[1], value=0.25, mode="add")
    assert star.nodes[1].radius == pytest.approx(0.75)
    with pytest.raises(skeletonlab.InvalidArgument):
        star.set_radius(nodes=[1], value=-2.0, mode="add")
    assert star.nodes[1].radius == pytest.approx(0.75)
    expect_replica_matches_server(star)


def test_midpoint(star):
    r = star.midpoint(1, 2)
    (m,) = r.added
    assert close_to(star.nodes[m].position, (1.5, 0, 0))
    assert (1, m) in star.links and (m, 2) in star.links and (1, 2) not in star.links
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.midpoint(1, 3)
    assert info.value.reason == "NOT_LINKED"
    expect_replica_matches_server(star)


def test_slide(star):
    star.slide(node=2, t=0.25)  # between 1 (t = 0) and 3
    assert close_to(star.nodes[2].position, (1.5, 0, 0))
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.slide(node=0, t=0.5)
    assert info.value.reason == "NOT_A_JOINT" and info.value.nodes == [0]
    with pytest.raises(skeletonlab.InvalidArgument):
        star.slide(node=2, t=1.5)
    expect_replica_matches_server(star)


def test_remove_joint_leaf_and_transfer(star):
    r = star.remove(nodes=[5])
    assert r.removed == [5] and (4, 6) in star.links
    star.remove(nodes=[9])
    assert 9 not in star.nodes
    star.remove(nodes=[0], policy="transfer", transfer_to=1)
    assert 0 not in star.nodes
    assert {(1, 2), (1, 4), (1, 7)} <= set(star.links)
    expect_replica_matches_server(star)


def test_remove_transfer_needs_a_target(star):
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        star.remove(nodes=[0], policy="transfer")
    assert info.value.reason == "BAD_PARAMETER"


def test_copy_and_paste(star):
    before = star.revision
    r = star.copy(nodes=[7, 8, 9], source=7)
    assert r.delta.empty and r.report.op == "copy"  # changes no document
    assert not r.committed and r.revision == before  # and is not a revision
    r = star.paste(destination=3)
    assert len(r.added) == 2
    positions = sorted(star.nodes[n].position for n in r.added)
    assert close_to(positions[0], (3, 0, 1)) and close_to(positions[1], (3, 0, 2))
    assert star.nodes[3].position == (3.0, 0.0, 0.0)
    expect_replica_matches_server(star)


def test_merge(star):
    r = star.merge(3, 6, position="midpoint")
    assert 6 in r.removed
    assert close_to(star.nodes[3].position, (1.5, 1.5, 0))
    assert (3, 5) in star.links
    assert star.info().loops == 1
    expect_replica_matches_server(star)


def test_link_and_unlink(star):
    star.link(3, 6)
    assert (3, 6) in star.links and star.info().loops == 1
    star.unlink(3, 6)
    assert (3, 6) not in star.links
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.unlink(1, 2)
    assert info.value.reason == "WOULD_SPLIT"
    assert (1, 2) in star.links
    expect_replica_matches_server(star)


def test_articulation(star):
    star.articulation(nodes=[2, 5], on=True)
    assert star.nodes[2].articulation and star.nodes[5].articulation
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.articulation(nodes=[3], on=True)
    assert info.value.reason == "NOT_A_JOINT" and info.value.nodes == [3]
    star.articulation(nodes=[5], on=False)
    assert not star.nodes[5].articulation
    expect_replica_matches_server(star)


# ------------------------------------------------------------------ branch mode

def test_prune(star):
    r = star.prune(branch=(2, 3))
    assert r.removed == [3] and 3 not in star.nodes
    assert star.info().kinds.leaf == 3  # 2 is the leaf now
    star.link(2, 6)  # arms x and y become a looping branch
    with pytest.raises(skeletonlab.FailedPrecondition):
        star.prune(branch=(1, 2))
    expect_replica_matches_server(star)


def test_remove_branch(star):
    r = star.remove_branch(branch="4-5")
    assert sorted(r.removed) == [4, 5, 6]
    assert star.info().kinds.branching == 0  # 0 is now a joint
    expect_replica_matches_server(star)


def test_remove_spurious(client):
    nodes, links = star_nodes()
    nodes.append((10, (-0.15, 0.0, 0.0), 0.1))  # its ball meets the centre's
    links.append((0, 10))
    with client.create("spurious", nodes=nodes, links=links) as doc:
        r = doc.remove_spurious()
        assert 10 in r.removed
        assert r.report.op == "remove-spurious"
        assert (0, 10) in r.report.branches
        assert len(doc.nodes) == 10
        again = doc.remove_spurious()
        assert again.delta.empty and not again.report.branches
        expect_replica_matches_server(doc)


def test_resample_one_branch_and_all(star):
    r = star.resample(branch=(3, 2), count=8)
    assert r.committed
    arm = sorted((n for n in star.nodes.values()
                  if n.position.x > 0 and n.position.y == 0 and n.position.z == 0),
                 key=lambda n: n.position.x)
    assert len(arm) == 7  # 8 with the branching end
    assert close_to(arm[-1].position, (3, 0, 0))
    for i, n in enumerate(arm, start=1):
        assert n.position.x == pytest.approx(3.0 * i / 7)
    star.resample(all=True, count=5)
    assert len(star.nodes) == 1 + 3 * 4
    with pytest.raises(skeletonlab.InvalidArgument):
        star.resample(all=True, count=1)
    expect_replica_matches_server(star)


def test_approximate(star):
    r = star.approximate(all=True)
    assert sorted(r.removed) == [1, 2, 4, 5, 7, 8]  # straight arms keep their ends
    assert len(star.nodes) == 4
    expect_replica_matches_server(star)


def test_smooth(client):
    nodes = [(i, (float(i), 0.5 if i % 2 else -0.5, 0.0), 0.1) for i in range(1, 8)]
    nodes[0] = (1, (1.0, 0.0, 0.0), 0.1)
    nodes[-1] = (7, (7.0, 0.0, 0.0), 0.1)
    links = [(i, i + 1) for i in range(1, 7)]
    with client.create("zigzag", nodes=nodes, links=links) as doc:
        spread = sum(abs(n.position.y) for n in doc.nodes.values())
        doc.smooth(iterations=3, strength=0.5)
        assert sum(abs(n.position.y) for n in doc.nodes.values()) < 0.5 * spread
        assert doc.nodes[1].position == (1.0, 0.0, 0.0)  # ends stay
        expect_replica_matches_server(doc)


def test_cleanup_clusters(client):
    nodes, links = star_nodes(length=4)
    # Crowd the first node of each arm right next to the branching node.
    crowded = {1: (0.05, 0, 0), 5: (0, 0.05, 0), 9: (0, 0, 0.05)}
    nodes = [(i, crowded.get(i, p), r) for i, p, r in nodes]
    with client.create("cluster", nodes=nodes, links=links) as doc:
        r = doc.cleanup_clusters()
        assert r.committed and r.removed
        assert set(r.removed) <= {1, 5, 9}
        assert doc.info().components == 1
        expect_replica_matches_server(doc)


# ------------------------------------------------------------------ skeleton-wide

def test_pose(star):
    star.pose(node=3, rotation=((0, 0, 1), math.pi / 2))  # pivot: the branching end
    assert close_to(star.nodes[3].position, (0, 3, 0))
    star.articulation(nodes=[8], on=True)
    star.pose(node=9, rotation=((1, 0, 0), math.pi / 2))  # pivot: articulation 8
    assert close_to(star.nodes[9].position, (0, -1, 2))
    assert close_to(star.nodes[7].position, (0, 0, 1))
    expect_replica_matches_server(star)


def test_transform_all(star):
    star.transform_all(translation=(1, 0, 0), scale=2.0, pivot=(0, 0, 0))
    assert close_to(star.nodes[3].position, (7, 0, 0))
    assert close_to(star.nodes[0].position, (1, 0, 0))
    star.transform_all(rotation=((0, 0, 1), math.pi))
    assert len(star.nodes) == 10
    expect_replica_matches_server(star)


def test_mesh_operations_without_mesh_fail(star):
    for call in (star.fix_external, star.estimate_radii, star.align_to_mesh,
                 lambda: star.recenter(method="sqem")):
        with pytest.raises(skeletonlab.FailedPrecondition) as info:
            call()
        assert info.value.reason == "NO_MESH"
    assert star.revision == 0


def test_command_by_name_and_recipe(star):
    r = star.command("set-radius", nodes=[1], value=0.7)
    assert star.nodes[1].radius == pytest.approx(0.7)
    r = star.apply([{"op": "move", "nodes": [3], "translation": (0, 1, 0)},
                    {"op": "set_radius", "nodes": [3], "value": 0.3}])
    assert [x.op for x in r.reports] == ["move", "set-radius"]
    assert r.revision == 2
    with pytest.raises(skeletonlab.InvalidArgument):
        star.command("no-such-op")


# ------------------------------------------------------------------ batches

def test_batch_is_one_revision_and_one_undo_step(star):
    with star.batch() as b:
        star.move(nodes=[3], translation=(0, 0, 1))
        b.set_radius(nodes=[3], value=0.5)
        b.add_node(anchor=6, position=(0, 4, 0))
        assert len(b) == 3
        assert star.revision == 0  # nothing sent yet
    assert b.result.revision == 1 and len(b.result.reports) == 3
    assert star.nodes[3] == skeletonlab.Node(3, (3.0, 0.0, 1.0), 0.5, False)
    assert 10 in star.nodes
    star.undo()
    assert star.nodes[3] == skeletonlab.Node(3, (3.0, 0.0, 0.0), 0.1, False)
    assert 10 not in star.nodes
    expect_replica_matches_server(star)


def test_batch_is_atomic(star):
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        with star.batch():
            star.move(nodes=[3], translation=(0, 0, 1))
            star.unlink(1, 2)  # would split: the whole batch is refused
    assert info.value.reason == "WOULD_SPLIT"
    assert star.info().revision == 0
    assert star.nodes[3].position == (3.0, 0.0, 0.0)


def test_batch_discarded_on_exception(star):
    with pytest.raises(RuntimeError):
        with star.batch() as b:
            star.move(nodes=[3], translation=(0, 0, 1))
            raise RuntimeError("changed my mind")
    assert b.result is None and star.info().revision == 0


def test_nested_batches_commit_once(star):
    with star.batch() as outer:
        star.move(nodes=[3], translation=(0, 0, 1))
        with star.batch():
            star.move(nodes=[6], translation=(0, 0, 1))
    assert outer.result.revision == 1 and len(outer.result.reports) == 2


def test_batch_names_a_misplaced_or_unknown_parameter(star):
    with pytest.raises(skeletonlab.InvalidArgument, match="unknown parameter.*count"):
        with star.batch() as b:
            b.smooth(count=3)  # smooth has no `count` (resample has)
    with pytest.raises(skeletonlab.InvalidArgument, match="request_id to doc.batch"):
        with star.batch() as b:
            b.move(nodes=[3], translation=(0, 0, 1), request_id="r1")
    assert star.info().revision == 0


# ------------------------------------------------------------------ command options

def test_validate_only(star):
    r = star.move(nodes=[3], translation=(1, 0, 0), validate_only=True)
    assert not r.committed and r.revision == 0 and r.changed == [3]
    assert star.info().revision == 0 and star.nodes[3].position == (3.0, 0.0, 0.0)


def test_expected_revision(star):
    star.move(nodes=[3], translation=(1, 0, 0), expected_revision=0)
    with pytest.raises(skeletonlab.Aborted) as info:
        star.move(nodes=[3], translation=(1, 0, 0), expected_revision=0)
    assert info.value.code == "ABORTED"
    assert star.nodes[3].position == (4.0, 0.0, 0.0)


def test_request_id_is_applied_once(star):
    first = star.move(nodes=[3], translation=(1, 0, 0), request_id="drag-1")
    again = star.move(nodes=[3], translation=(1, 0, 0), request_id="drag-1")
    assert again.revision == first.revision == 1
    assert star.info().revision == 1
    assert star.nodes[3].position == (4.0, 0.0, 0.0)


def test_merge_key_makes_one_undo_step(star):
    for _ in range(3):
        star.move(nodes=[3], translation=(0, 0, 1), merge_key="drag")
    assert star.nodes[3].position == (3.0, 0.0, 3.0)
    star.undo()
    assert star.nodes[3].position == (3.0, 0.0, 0.0)


def test_unknown_option_is_refused(star):
    with pytest.raises(skeletonlab.InvalidArgument):
        star.move(nodes=[3], translation=(0, 0, 1), expect_revision=0)


def test_progress_variant_of_apply(star):
    events = []
    r = star.resample(all=True, count=6, progress=events.append)
    assert r.committed and r.revision == 1
    assert events and all(isinstance(e, skeletonlab.Progress) for e in events)
    assert all(-1 <= e.fraction <= 1 and e.stage for e in events)
    expect_replica_matches_server(star)


# ------------------------------------------------------------------ undo and redo

def test_undo_redo(star):
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.undo()
    assert info.value.reason == "NOTHING_TO_UNDO"
    star.move(nodes=[3], translation=(0, 0, 1))
    u = star.undo()
    assert u.revision == 2 and u.step_revision == 1 and u.op == "move"
    assert star.nodes[3].position == (3.0, 0.0, 0.0)
    r = star.redo()
    assert r.revision == 3
    assert star.nodes[3].position == (3.0, 0.0, 1.0)
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.redo()
    assert info.value.reason == "NOTHING_TO_REDO"
    star.undo()
    star.move(nodes=[6], translation=(0, 0, 1))  # a new edit clears redo
    with pytest.raises(skeletonlab.FailedPrecondition):
        star.redo()
    expect_replica_matches_server(star)


# ------------------------------------------------------------------ selection

def test_selection(star):
    s = star.select(nodes=[1, 2])
    assert s.nodes == [1, 2]
    assert sorted(star.select(kind="leaf").nodes) == [3, 6, 9]
    assert sorted(star.select(nodes=[0], mode="add").nodes) == [0, 3, 6, 9]
    assert sorted(star.select(nodes=[3], mode="remove").nodes) == [0, 6, 9]
    assert sorted(star.undo_selection().nodes) == [0, 3, 6, 9]
    assert sorted(star.redo_selection().nodes) == [0, 6, 9]
    b = star.select(branches=[(1, 2)])
    assert (1, 2) in b.branches or (0, 1) in b.branches
    assert sorted(star.select(branches=["4-5"], branch_nodes=True).nodes) == [0, 4, 5, 6]
    assert len(star.select(all=True).nodes) == 10
    empty = star.select(none=True)
    assert empty.nodes == [] and empty.branches == []
    assert star.selection().nodes == []
    with pytest.raises(skeletonlab.NotFound) as info:
        star.select(nodes=[42])
    assert 42 in info.value.nodes
    with pytest.raises(skeletonlab.InvalidArgument):
        star.select(kind="tentacle")


def test_deleted_nodes_leave_the_selection(star):
    star.select(nodes=[2, 3])
    star.prune(branch=(2, 3))
    assert star.selection().nodes == [2]


# ------------------------------------------------------------------ comments

def test_comments(star):
    c1 = star.comment("check this tip", node=3)
    c2 = star.comment("too straight", branch=(4, 5))
    c3 = star.comment("looks good overall")
    assert c1.node == 3 and c1.branch is None and close_to(c1.position, (3, 0, 0))
    assert c2.branch in ((4, 5), (5, 6), (0, 4)) and c2.node is None
    assert c3.node is None and c3.branch is None
    assert {c.id for c in star.comments()} == {c1.id, c2.id, c3.id}
    edited = star.edit_comment(c1, "check this tip again")
    assert edited.text == "check this tip again"
    star.resolve_comment(c2)
    assert {c.id for c in star.comments()} == {c1.id, c3.id}
    assert c2.id in {c.id for c in star.comments(include_resolved=True)}
    star.delete_comment(c3.id)
    assert {c.id for c in star.comments(include_resolved=True)} == {c1.id, c2.id}
    with pytest.raises(skeletonlab.InvalidArgument):
        star.comment("")
    with pytest.raises(skeletonlab.NotFound):
        star.comment("on nothing", node=77)


def test_comment_keeps_position_when_node_is_deleted(star):
    c = star.comment("tip", node=3)
    star.prune(branch=(2, 3))
    (kept,) = [x for x in star.comments() if x.id == c.id]
    assert close_to(kept.position, (3, 0, 0))


# ------------------------------------------------------------------ files

def test_export_import_round_trip_json(client, star, tmp_path):
    star.move(nodes=[3], translation=(0, 0.25, 0))
    star.articulation(nodes=[5], on=True)
    star.comment("kept by the native format", node=2)
    path = tmp_path / "star.json"
    report = star.export(path)
    assert report.path == str(path) and report.format == "json"
    assert report.nodes == 10 and report.links == 9 and report.revision == 2
    assert report.size == os.path.getsize(path)
    with client.import_file(path) as copy:
        assert copy.import_report.format == "json"
        assert copy.import_report.nodes == 10
        assert dict(copy.nodes) == dict(star.nodes)
        assert set(copy.links) == set(star.links)
        assert [c.text for c in copy.comments()] == ["kept by the native format"]


def test_export_formats_and_past_revision(client, star, tmp_path):
    star.move(nodes=[3], translation=(0, 0, 5))
    star.move(nodes=[3], translation=(0, 0, 5))
    report = star.export(tmp_path / "old.skel", revision=1)
    assert report.revision == 1 and report.format == "skel"
    with client.import_file(tmp_path / "old.skel") as old:
        assert old.nodes[3].position == (3.0, 0.0, 5.0)
    # Revision 0 is the document as created, not "the current one".
    report = star.export(tmp_path / "zero.skel", revision=0)
    assert report.revision == 0
    with client.import_file(tmp_path / "zero.skel") as zero:
        assert zero.nodes[3].position == (3.0, 0.0, 0.0)
    assert star.info(revision=0).revision == 0
    assert star.skeleton(revision=0).nodes[3].position == (3.0, 0.0, 0.0)
    assert star.check(revision=0).revision == 0
    with pytest.raises(skeletonlab.NotFound):
        star.info(revision=99)
    report = star.export(tmp_path / "star.cg")
    assert "radii" in report.lost
    data, report = star.export_bytes("obj")
    assert data.count(b"\nv ") + data.startswith(b"v ") >= 10 and report.path is None
    with pytest.raises(skeletonlab.InvalidArgument):
        star.export(tmp_path / "star.unknown")
    assert not (tmp_path / "star.unknown").exists()


def test_import_real_files(client):
    with client.import_file(data_path("skeletons", "dino.skel")) as dino:
        assert dino.import_report.format == "skel"
        assert len(dino.nodes) == 199 and len(dino.links) == 198
        assert dino.name == "dino"
    with client.import_file(data_path("skeletons", "neuron.swc"), name="neuron") as neuron:
        assert neuron.name == "neuron" and len(neuron.nodes) == 847


def test_import_streams_large_files(client, tmp_path):
    nodes, links = chain_nodes(100000)
    lines = [f"# D:3 NV:{len(nodes)} NE:{len(links)}"]
    lines += [f"v {p[0]} {p[1]} {p[2]}" for _, p, _ in nodes]
    lines += [f"e {a + 1} {b + 1}" for a, b in links]
    path = tmp_path / "long.cg"
    path.write_text("\n".join(lines) + "\n")
    assert path.stat().st_size > 2 * (1 << 20)  # several chunks
    with client.import_file(path, live=False) as doc:
        assert doc.info().nodes == 100000


def test_import_malformed_file_names_the_line(client, tmp_path):
    path = tmp_path / "bad.cg"
    path.write_text("# D:3 NV:2 NE:1\nv 0 0 0\nv nan 0 0\ne 1 2\n")
    before = len(client.documents())
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        client.import_file(path)
    assert info.value.line == 3
    assert isinstance(info.value, ValueError)
    assert len(client.documents()) == before


# ------------------------------------------------------------------ history

def test_history_and_restore(star):
    star.move(nodes=[3], translation=(0, 0, 1))
    star.prune(branch=(5, 6))
    star.undo()
    revisions = star.history()
    assert [r.revision for r in revisions] == [3, 2, 1, 0]
    assert [r.kind for r in revisions] == ["undo", "edit", "edit", "create"]
    assert [r.of_revision for r in revisions] == [2, None, None, None]  # the prune undone
    assert revisions[2].op == "move" and revisions[2].author == "local"
    assert revisions[0].time.year >= 2024
    assert len(star.history(limit=2)) == 2
    with_deltas = star.history(include_deltas=True)
    assert with_deltas[2].delta.changed == [3]
    # The undo brought back revision 1's skeleton: restoring it changes
    # nothing and is not a revision.
    r = star.restore(1)
    assert r.revision == 3 and r.delta.empty
    assert len(star.history()) == 4
    old = star.skeleton(revision=0)
    r = star.restore(0)
    assert r.revision == 4
    assert (star.history()[0].kind, star.history()[0].of_revision) == ("restore", 0)
    assert dict(star.nodes) == dict(old.nodes)
    with pytest.raises(skeletonlab.NotFound):
        star.restore(99)
    expect_replica_matches_server(star)


# ------------------------------------------------------------------ errors

def test_unknown_node_error_carries_the_node(star):
    with pytest.raises(skeletonlab.NotFound) as info:
        star.move(nodes=[3, 99], translation=(0, 0, 1))
    e = info.value
    assert e.nodes == [99] and e.code == "NOT_FOUND" and e.reason
    assert "99" in str(e)
    assert star.nodes[3].position == (3.0, 0.0, 0.0)


def test_client_side_parameter_errors(star):
    with pytest.raises(skeletonlab.InvalidArgument):
        star.move(nodes=[3], translation=(0, 1))
    with pytest.raises(skeletonlab.InvalidArgument):
        star.move(nodes=["3"], translation=(0, 0, 1))
    with pytest.raises(skeletonlab.InvalidArgument):
        star.resample(all=True)
    with pytest.raises(skeletonlab.InvalidArgument):
        star.remove_branch(branch="4-5-6")
    with pytest.raises(skeletonlab.InvalidArgument):
        star.transform(nodes=[1], rotation="quarter turn")
    assert star.info().revision == 0


def test_non_finite_values_are_refused_by_the_server(star):
    with pytest.raises(skeletonlab.InvalidArgument):
        star.move(nodes=[3], translation=(float("nan"), 0, 0))
    assert star.info().revision == 0


# ------------------------------------------------------------------ watch

def test_watch_iterates_events(star):
    with star.watch() as feed:
        events = iter(feed)
        first = next(events)
        assert first.kind == "snapshot" and first.reason == "initial"
        assert len(first.skeleton.nodes) == 10
        star.move(nodes=[3], translation=(0, 0, 1))
        change = next(e for e in events if e.kind == "change")
        assert change.revision == 1 and change.op == "move" and change.author == "local"
        assert change.delta.changed == [3]
        star.comment("a note", node=1)
        comment = next(e for e in events if e.kind == "comment")
        assert comment.action == "added" and comment.comment.text == "a note"
    with star.watch(from_revision=0, include_skeleton=False) as feed:
        first = next(iter(feed))
        assert first.kind == "snapshot" and first.skeleton is None


def test_watch_from_revision_replays_missed_changes(star):
    for i in range(3):
        star.move(nodes=[3], translation=(0, 0, 1))
    with star.watch(from_revision=1) as feed:
        events = iter(feed)
        got = [next(events) for _ in range(2)]
    assert [(e.kind, e.revision) for e in got] == [("change", 2), ("change", 3)]
