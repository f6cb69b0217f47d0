"""Node annotations through the Python package against a real server:
Node.type, .tags, .locked and .kind in the replica and in a fresh read,
set_type (by name and number), tag, untag, lock and unlock, the
protect_types= of the automatic operations with the kept nodes of their
reports, select(type=, tag=), the type, tag and lock counts of
DocumentInfo, and the soma fields of CheckReport.

The star (conftest.star): branching node 0 at the origin, arms 1-2-3 (+x),
4-5-6 (+y), 7-8-9 (+z), radii 0.1.
"""

import pytest

import skeletonlab
from conftest import close_to, expect_replica_matches_server


# ------------------------------------------------------------------ types

def test_set_type_by_name_and_number(star):
    r = star.set_type([0], "soma")
    assert r.committed and r.changed == [0] and r.report.op == "set-type"
    star.set_type([1, 2, 3], 2)
    star.set_type(nodes=4, type="basal-dendrite")
    star.set_type([5], "APICAL_DENDRITE")
    star.set_type([6], 12)  # a custom type
    nodes = star.nodes
    assert nodes[0].type == 1 and nodes[0].type_name == "soma"
    assert [nodes[i].type for i in (1, 2, 3)] == [2, 2, 2]
    assert nodes[4].type == 3 and nodes[4].type_name == "basal_dendrite"
    assert nodes[5].type == 4 and nodes[6].type == 12 and nodes[6].type_name == ""
    assert nodes[7].type == 0 and nodes[7].type_name == "undefined"
    info = star.info()
    assert info.types == {0: 3, 1: 1, 2: 3, 3: 1, 4: 1, 12: 1}
    assert info.tags == {} and info.locked == 0
    expect_replica_matches_server(star)


def test_set_type_refuses_bad_values_before_sending(star):
    for bad in ("tentacle", -1, 1.5, True, 2 ** 32, "", (1,)):
        with pytest.raises(skeletonlab.InvalidArgument) as info:
            star.set_type([1], bad)
        assert info.value.reason == "BAD_PARAMETER"
    assert star.info().revision == 0


def test_undo_of_set_type_restores_the_type(star):
    star.set_type([2, 3], "axon")
    assert star.nodes[3].type == 2
    u = star.undo()
    assert sorted(u.delta.changed) == [2, 3]
    assert star.nodes[2].type == 0 and star.nodes[3].type == 0
    assert star.info().types == {0: 10}
    star.redo()
    assert star.nodes[3].type == 2
    expect_replica_matches_server(star)


def test_select_by_type_and_by_tag(star):
    star.set_type([0], "soma")
    star.set_type([7, 8, 9], "axon")
    assert star.select(type="soma").nodes == [0]
    assert sorted(star.select(type=2).nodes) == [7, 8, 9]
    assert sorted(star.select(type="soma", mode="add").nodes) == [0, 7, 8, 9]
    star.tag([3, 6], "ends")
    assert sorted(star.select(tag="ends").nodes) == [3, 6]
    assert star.select(tag="nobody-has-this").nodes == []
    with pytest.raises(skeletonlab.InvalidArgument):
        star.select(type="tentacle")
    with pytest.raises(skeletonlab.InvalidArgument):
        star.select(tag="")


# ------------------------------------------------------------------ tags

def test_tag_and_untag(star):
    r = star.tag([3, 6, 9], "ends")
    assert sorted(r.changed) == [3, 6, 9] and r.report.op == "tag"
    star.tag(9, "check me")
    nodes = star.nodes
    assert nodes[9].tags == ("check me", "ends")  # a sorted tuple
    assert "ends" in nodes[3].tags and nodes[0].tags == ()
    assert star.info().tags == {"check me": 1, "ends": 3}
    star.untag([3, 9], "ends")
    assert star.nodes[3].tags == () and star.nodes[9].tags == ("check me",)
    assert star.info().tags == {"check me": 1, "ends": 1}
    with pytest.raises(skeletonlab.InvalidArgument):
        star.tag([1], None)  # the tag is required
    expect_replica_matches_server(star)


# ------------------------------------------------------------------ locks

def test_a_locked_node_refuses_a_move_until_unlocked(star):
    r = star.lock([3])
    assert r.revision == 1 and r.changed == [3]
    assert star.nodes[3].locked and not star.nodes[2].locked
    assert star.info().locked == 1
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        star.move([3], (0, 0, 1))
    assert info.value.code == "FAILED_PRECONDITION"
    assert info.value.reason == "NODE_LOCKED"
    assert 3 in info.value.nodes
    # Nothing changed.
    assert star.info().revision == 1
    assert close_to(star.skeleton().nodes[3].position, (3, 0, 0))
    # Annotations are allowed on a locked node.
    star.set_type([3], "end_point")
    star.unlock(3)
    assert not star.nodes[3].locked and star.info().locked == 0
    r = star.move([3], (0, 0, 1))
    assert r.committed and r.changed == [3]
    assert close_to(star.nodes[3].position, (3, 0, 1))
    assert star.nodes[3].type == 6
    expect_replica_matches_server(star)


# ------------------------------------------------------------------ kinds

def test_node_kind_follows_the_links(star):
    nodes = star.nodes
    assert nodes[0].kind == "branching" and nodes[0].degree == 3
    assert nodes[1].kind == "joint" and nodes[3].kind == "leaf"
    fresh = star.skeleton().nodes
    assert {i: n.kind for i, n in fresh.items()} == {i: n.kind for i, n in nodes.items()}
    # Removing the leaf 3 makes 2 a leaf; unlinking 0-7 leaves 0 a joint.
    star.remove([3])
    assert star.nodes[2].kind == "leaf"
    r = star.add_node(anchor=2, position=(3, 0, 0))
    (new,) = r.added
    assert star.nodes[new].kind == "leaf" and star.nodes[2].kind == "joint"
    # A node made by hand or read from a delta has no degree.
    hand = skeletonlab.Node(1, (0, 0, 0), 0.1)
    assert hand.degree is None and hand.kind is None
    assert all(n.kind is None for n in r.delta.added_nodes)
    # The degree takes no part in equality.
    assert star.nodes[1] == skeletonlab.Node(1, skeletonlab.Vec3(1.0, 0.0, 0.0), 0.1, False)
    expect_replica_matches_server(star)


def test_kinds_of_an_isolated_node(client):
    doc = client.create("two", nodes=[(0, (0, 0, 0), 0.1), (1, (1, 0, 0), 0.1),
                                      (2, (5, 0, 0), 0.1)],
                        links=[(0, 1)])
    try:
        assert doc.nodes[2].kind == "isolated" and doc.nodes[0].kind == "leaf"
        doc.link(1, 2)
        assert doc.nodes[2].kind == "leaf" and doc.nodes[1].kind == "joint"
    finally:
        doc.close()


# ------------------------------------------------------------------ protect_types

@pytest.fixture
def bent(client):
    """A chain 0-1-2-3-4 along x whose middle node 2 sits at y = 1."""
    doc = client.create("bent", nodes=[(0, (0, 0, 0), 0.1), (1, (1, 0, 0), 0.1),
                                       (2, (2, 1, 0), 0.1), (3, (3, 0, 0), 0.1),
                                       (4, (4, 0, 0), 0.1)],
                        links=[(0, 1), (1, 2), (2, 3), (3, 4)])
    yield doc
    doc.close()


def test_protected_types_are_kept_by_automatic_operations(bent):
    bent.set_type([2], "soma")
    r = bent.smooth(all=True, iterations=1, validate_only=True)  # somas by default
    assert 2 in r.report.kept and 2 in r.kept and 2 not in r.changed
    r = bent.smooth(all=True, iterations=1, protect_types=[], validate_only=True)
    assert 2 in r.changed and r.report.kept == [] and r.kept == []
    r = bent.smooth(all=True, iterations=1, protect_types=(), validate_only=True)
    assert 2 in r.changed
    bent.set_type([1], "axon")
    r = bent.smooth(all=True, iterations=1, protect_types=["soma", 2], validate_only=True)
    assert sorted(r.report.kept) == [1, 2]
    r = bent.smooth(all=True, iterations=1, protect_types=["axon"], validate_only=True)
    assert r.report.kept == [1] and 2 in r.changed
    # A locked node is kept whatever the types.
    bent.lock([3])
    r = bent.smooth(all=True, iterations=1, protect_types=[])
    assert r.committed and 3 in r.report.kept and 3 not in r.changed
    assert close_to(bent.nodes[3].position, (3, 0, 0))
    expect_replica_matches_server(bent)


def test_protect_types_in_a_batch_and_by_command(bent):
    bent.set_type([2], 1)
    with bent.batch(validate_only=True) as b:
        b.smooth(all=True, iterations=1)
        b.command("smooth", all=True, iterations=1, protect_types=[])
    assert 2 in b.result.reports[0].kept and b.result.reports[1].kept == []
    assert b.result.kept == b.result.reports[0].kept


# ------------------------------------------------------------------ check

def test_check_reports_somas_per_component(client):
    doc = client.create("two parts", nodes=[(0, (0, 0, 0), 0.3), (1, (1, 0, 0), 0.2),
                                            (2, (2, 0, 0), 0.1), (3, (0, 5, 0), 0.2),
                                            (4, (1, 5, 0), 0.2)],
                        links=[(0, 1), (1, 2), (3, 4)])
    try:
        c = doc.check()
        assert c.typed is False and c.somas == []
        assert c.components_without_soma == [] and c.components_with_several_somas == []
        doc.set_type([0, 2], "soma")
        doc.set_type([1, 3, 4], "axon")
        c = doc.check()
        assert c.typed is True and sorted(c.somas) == [0, 2]
        assert c.components_without_soma == [3]
        assert c.components_with_several_somas == [0]
        assert c.to_dict()["components_without_soma"] == [3]
        doc.set_type([1], "soma")  # 0-1-2: one soma, named by its largest node
        c = doc.check()
        assert c.somas == [0] and c.components_with_several_somas == []
    finally:
        doc.close()


# ------------------------------------------------------------------ values

def test_create_with_annotated_nodes(client):
    doc = client.create("annotated", nodes=[(0, (0, 0, 0), 0.5, False, "soma", ["a", "b"], True),
                                            {"id": 1, "position": (1, 0, 0), "radius": 0.1,
                                             "type": 2, "tags": ["b"]},
                                            (2, (2, 0, 0), 0.1)],
                        links=[(0, 1), (1, 2)])
    try:
        n = doc.nodes
        assert (n[0].type, n[0].tags, n[0].locked, n[0].kind) == (1, ("a", "b"), True, "leaf")
        assert (n[1].type, n[1].tags, n[1].locked, n[1].kind) == (2, ("b",), False, "joint")
        assert (n[2].type, n[2].tags, n[2].locked) == (0, (), False)
        info = doc.info()
        assert info.types == {0: 1, 1: 1, 2: 1} and info.tags == {"a": 1, "b": 2}
        assert info.locked == 1
        expect_replica_matches_server(doc)
    finally:
        doc.close()


def test_nodes_and_counts_in_snapshots(star):
    star.set_type([0], "soma")
    star.tag([3], "ends")
    star.lock([9])
    with star.watch() as w:
        snapshot = next(iter(w))
    assert snapshot.kind == "snapshot"
    nodes = snapshot.skeleton.nodes
    assert nodes[0].type == 1 and nodes[3].tags == ("ends",) and nodes[9].locked
    assert nodes[0].kind == "branching" and nodes[9].kind == "leaf"
    assert snapshot.document.types == {0: 9, 1: 1}
    assert snapshot.document.tags == {"ends": 1} and snapshot.document.locked == 1


# ------------------------------------------------------------ counts, limits

def test_counts_of_an_old_revision_and_of_the_listing(client, star):
    star.set_type([1, 2], "axon")
    star.tag([3], "ends")
    star.lock([4])
    old = star.info(revision=0)
    assert old.types == {0: 10} and old.tags == {} and old.locked == 0
    now = star.info()
    assert now.types == {0: 8, 2: 2} and now.tags == {"ends": 1} and now.locked == 1
    assert now.distinct_tags == 1
    listed = [d for d in client.documents() if d.id == star.id][0]
    assert listed.types == now.types and listed.tags == now.tags and listed.locked == 1


def test_too_many_protected_types_are_refused(star):
    with pytest.raises(skeletonlab.InvalidArgument) as info:
        star.smooth(all=True, protect_types=list(range(300)))
    assert info.value.reason == "TOO_MANY_TYPES"
    assert star.info().revision == 0
    # Repeats count once.
    star.smooth(all=True, protect_types=[1] * 1000)


def test_resample_and_approximate_keep_tagged_nodes(star):
    star.tag([2], "synapse")
    before = star.nodes[2]
    r = star.resample(all=True, count=6)
    assert 2 in r.report.kept
    after = star.nodes[2]
    assert after.position == before.position and after.tags == ("synapse",)
    star.approximate(all=True, tolerance=10.0)
    assert 2 in star.nodes and star.nodes[2].tags == ("synapse",)
