"""The skeleton as NumPy arrays: doc.node_ids, positions, radii, link_array
and link_rows (and the same on a SkeletonState), checked against the node
list on known documents, before and after edits; and the package without
NumPy."""

import os
import subprocess
import sys

import numpy as np
import pytest

import skeletonlab
from conftest import expect_replica_matches_server


def expect_arrays_match(state):
    """The arrays of a SkeletonState (or Document) against its node list."""
    snapshot = state.snapshot() if isinstance(state, skeletonlab.Document) else state
    ids = sorted(snapshot.nodes)
    node_ids, positions, radii = state.node_ids, state.positions, state.radii
    links, rows = state.link_array, state.link_rows
    assert node_ids.dtype == np.uint64 and node_ids.shape == (len(ids),)
    assert positions.dtype == np.float64 and positions.shape == (len(ids), 3)
    assert radii.dtype == np.float64 and radii.shape == (len(ids),)
    assert links.dtype == np.uint64 and links.shape == (len(snapshot.links), 2)
    assert rows.dtype == np.int64 and rows.shape == links.shape
    assert node_ids.tolist() == ids
    for row, nid in enumerate(ids):
        node = snapshot.nodes[nid]
        assert positions[row].tolist() == list(node.position)
        assert radii[row] == node.radius
    assert [tuple(l) for l in links.tolist()] == sorted(snapshot.links)
    assert (node_ids[rows] == links).all()


def test_arrays_of_a_known_document(star):
    assert star.node_ids.tolist() == list(range(10))
    assert star.positions[3].tolist() == [3.0, 0.0, 0.0]
    assert star.positions[6].tolist() == [0.0, 3.0, 0.0]
    assert star.positions[9].tolist() == [0.0, 0.0, 3.0]
    assert star.radii.tolist() == [0.1] * 10
    assert star.link_array.tolist() == [[0, 1], [0, 4], [0, 7], [1, 2], [2, 3], [4, 5],
                                        [5, 6], [7, 8], [8, 9]]
    expect_arrays_match(star)
    # Segment lengths from the row numbers: every link of the star is 1 long.
    ends = star.positions[star.link_rows]
    assert ends.shape == (9, 2, 3)
    assert np.allclose(np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1), 1.0)


def test_arrays_follow_edits(star):
    star.move(nodes=[3], translation=(0, 0, 0.5))
    star.set_radius(nodes=[0], value=0.4)
    expect_arrays_match(star)
    assert star.positions[3].tolist() == [3.0, 0.0, 0.5]
    assert star.radii[0] == 0.4
    r = star.add_node(anchor=9, position=(0, 0, 4), radius=0.2)
    (new,) = r.added
    assert new == 10 and star.node_ids[-1] == 10
    assert star.positions[-1].tolist() == [0.0, 0.0, 4.0] and star.radii[-1] == 0.2
    assert star.link_array[-1].tolist() == [9, 10]
    star.prune(branch=(5, 6))
    expect_replica_matches_server(star)
    expect_arrays_match(star)
    assert 6 not in star.node_ids.tolist() and len(star.node_ids) == 10
    star.undo()
    star.undo()
    expect_arrays_match(star)
    assert star.node_ids.tolist() == list(range(10))


def test_rows_are_in_increasing_id_order(client):
    nodes = [(17, (1.0, 2.0, 3.0), 0.5), (0, (0.0, 0.0, 0.0), 0.25), (5, (4.0, 5.0, 6.0), 1.0)]
    doc = client.create("sparse", nodes=nodes, links=[(17, 0), (5, 17)])
    assert doc.node_ids.tolist() == [0, 5, 17]
    assert doc.positions.tolist() == [[0, 0, 0], [4, 5, 6], [1, 2, 3]]
    assert doc.radii.tolist() == [0.25, 1.0, 0.5]
    assert doc.link_array.tolist() == [[0, 17], [5, 17]]
    assert doc.link_rows.tolist() == [[0, 2], [1, 2]]
    expect_arrays_match(doc)
    doc.close()


def test_empty_document(client):
    doc = client.create("empty")
    assert doc.positions.shape == (0, 3) and doc.radii.shape == (0,)
    assert doc.node_ids.shape == (0,) and doc.link_array.shape == (0, 2)
    assert doc.link_rows.shape == (0, 2)
    doc.close()


def test_arrays_are_read_only_and_made_once_per_revision(star):
    positions = star.positions
    assert not positions.flags.writeable
    with pytest.raises(ValueError):
        positions[0, 0] = 1.0
    assert star.positions is positions  # the same revision: the same arrays
    mine = positions.copy()
    mine[0, 0] = 1.0
    assert star.positions[0, 0] == 0.0
    snapshot = star.snapshot()
    star.move(nodes=[1], translation=(0, 1, 0))
    assert star.positions is not positions
    assert star.positions[1].tolist() == [1.0, 1.0, 0.0]
    assert snapshot.positions[1].tolist() == [1.0, 0.0, 0.0]  # a snapshot keeps its revision


def test_arrays_of_a_past_revision(star):
    star.move(nodes=[2], translation=(0, 0, 1))
    before = star.skeleton(revision=0)
    assert before.positions[2].tolist() == [2.0, 0.0, 0.0]
    assert star.skeleton().positions[2].tolist() == [2.0, 0.0, 1.0]
    expect_arrays_match(before)


_WITHOUT_NUMPY = """
import sys
sys.modules["numpy"] = None  # as if NumPy were not installed
import skeletonlab
with skeletonlab.connect(sys.argv[1]) as client:
    doc = client.create("no numpy", nodes=[(0, (0, 0, 0), 1.0)])
    print(len(doc.nodes), doc.nodes[0].radius)
    for name in ("positions", "radii", "node_ids", "link_array", "link_rows"):
        try:
            getattr(doc, name)
        except ImportError as e:
            print(name, "ImportError:", e)
"""


def test_without_numpy_the_arrays_say_what_to_install(server):
    result = subprocess.run([sys.executable, "-c", _WITHOUT_NUMPY, server.address],
                            env=os.environ, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            universal_newlines=True, timeout=120)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == "1 1.0"  # the rest of the package works
    assert [line.split()[0] for line in lines[1:]] == ["positions", "radii", "node_ids",
                                                       "link_array", "link_rows"]
    for line in lines[1:]:
        assert "ImportError:" in line and "python3-numpy" in line and "NumPy" in line
