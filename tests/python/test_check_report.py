"""The check report's mesh figures (mesh_attached, mesh_closed, the distances
to the surface, the centeredness's node count and largest value), what it
says for an open mesh, and OpResult.would_be_revision with validate_only.

The chain 0-1-2 stands on the vertical axis of the unit cube, at heights 0.2,
0.5 and 0.8: its distances to a closed cube's surface are 0.2, 0.5 and 0.2;
the open cube (tests/data/meshes/open_cube.off) has no top face, so node 2's
nearest surface is a side, 0.5 away.
"""

import math

import pytest

import skeletonlab
from conftest import data_path

OPEN_NOTE = "the mesh is open: inside/outside is not defined"


@pytest.fixture
def chain(client):
    nodes = [(0, (0.5, 0.5, 0.2), 0.1), (1, (0.5, 0.5, 0.5), 0.1), (2, (0.5, 0.5, 0.8), 0.1)]
    doc = client.create("axis", nodes=nodes, links=[(0, 1), (1, 2)])
    yield doc
    doc.close()


def test_check_with_an_open_mesh(chain):
    chain.attach_mesh(data_path("meshes", "open_cube.off"))
    c = chain.check()
    assert c.mesh_attached and not c.mesh_closed and not c.has_mesh
    assert c.mesh_state == "open"
    assert c.nodes_outside == 0 and c.outside_nodes == []  # not computed: undefined
    assert math.isclose(c.surface_distance_mean, (0.2 + 0.5 + 0.5) / 3, abs_tol=1e-9)
    assert math.isclose(c.surface_distance_max, 0.5, abs_tol=1e-9)
    assert c.farthest_from_surface in (1, 2)
    # Every node's plane cuts the four walls in a closed square around it.
    assert c.centeredness_nodes == 3
    assert 0 <= c.centeredness <= c.max_centeredness < 1e-9
    text = str(c)
    assert OPEN_NOTE in text
    assert "nodes outside the mesh         - (the mesh is open" in text
    assert "distance to the surface        mean 0.4, largest 0.5 (node " in text
    assert "centeredness                   " in text and "over 3 nodes" in text
    assert OPEN_NOTE in repr(c) and "outside" not in repr(c).replace(OPEN_NOTE, "")
    d = c.to_dict()
    assert d["mesh_attached"] is True and d["mesh_closed"] is False
    assert d["centeredness_nodes"] == 3


def test_check_with_a_closed_mesh(chain):
    chain.attach_mesh(data_path("meshes", "quad_cube.obj"))
    c = chain.check()
    assert c.mesh_attached and c.mesh_closed and c.has_mesh and c.mesh_state == "closed"
    assert c.nodes_outside == 0
    assert math.isclose(c.surface_distance_mean, 0.3, abs_tol=1e-9)
    assert math.isclose(c.surface_distance_max, 0.5, abs_tol=1e-9)
    assert c.farthest_from_surface == 1
    assert c.centeredness_nodes == 3 and c.max_centeredness < 1e-9
    assert "nodes outside the mesh         0\n" in str(c) and OPEN_NOTE not in str(c)
    chain.move(nodes=[2], translation=(0, 0, 0.9))  # to height 1.7, 0.7 above the top
    c = chain.check()
    assert c.nodes_outside == 1 and c.outside_nodes == [2]
    assert math.isclose(c.surface_distance_max, 0.7, abs_tol=1e-9)
    assert c.farthest_from_surface == 2
    assert math.isclose(c.surface_distance_mean, (0.2 + 0.5 + 0.7) / 3, abs_tol=1e-9)
    assert "nodes outside the mesh         1 (2)" in str(c)
    assert "closed mesh, 1 node outside" in repr(c)


def test_check_without_a_mesh(chain):
    c = chain.check()
    assert not c.mesh_attached and not c.mesh_closed and not c.has_mesh
    assert c.mesh_state == "none"
    assert c.surface_distance_mean == -1 and c.surface_distance_max == -1
    assert c.farthest_from_surface == 0
    assert c.centeredness == -1 and c.max_centeredness == -1 and c.centeredness_nodes == 0
    text = str(c)
    assert "mesh                           none" in text
    assert "distance to the surface        - (no mesh)" in text
    assert "no mesh" in repr(c)


def test_check_report_defaults_keep_old_constructions():
    kinds = skeletonlab.Kinds()
    c = skeletonlab.CheckReport(0, 0, 0, kinds, 0, 0, 0, 0, 0, 0, False, 0, [], 0, [], 0, [],
                                0, 0, 0, 0.0, -1.0)
    assert not c.mesh_attached and c.surface_distance_max == -1 and c.max_centeredness == -1
    assert c.mesh_state == "none"


def test_would_be_revision_with_validate_only(chain):
    r = chain.move(nodes=[1], translation=(0.1, 0, 0), validate_only=True)
    assert not r.committed and r.revision == 0 and r.would_be_revision == 1
    assert r.changed == [1] and chain.revision == 0
    assert chain.nodes[1].position == (0.5, 0.5, 0.5)  # nothing changed
    nothing = chain.remove_spurious(validate_only=True)  # an empty delta
    assert not nothing.committed and nothing.delta.empty and nothing.would_be_revision == 0
    done = chain.move(nodes=[1], translation=(0.1, 0, 0))
    assert done.committed and done.revision == 1 and done.would_be_revision == 0
    with chain.batch(validate_only=True) as batch:
        chain.smooth()
        chain.set_radius(nodes=[0], value=0.3)
    assert not batch.result.committed and batch.result.would_be_revision == 2
    assert chain.info().revision == 1
