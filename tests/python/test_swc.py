"""doc.to_swc() and client.from_swc(): SWC text through the server's export
and import, round trips with types and radii on the typed neuron."""

import pytest

import skeletonlab
from conftest import data_path

NEURON_TYPES = {1: 3, 2: 211, 3: 422, 4: 211}


@pytest.fixture
def neuron(client):
    doc = client.import_file(data_path("skeletons", "neuron.swc"))
    yield doc
    doc.close()


def samples(text):
    """The sample lines of SWC text as tuples (id, type, x, y, z, r, parent)."""
    out = []
    for line in text.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            i, t, x, y, z, r, p = line.split()
            out.append((int(i), int(t), float(x), float(y), float(z), float(r), int(p)))
    return out


def test_to_swc_is_the_documents_swc(neuron):
    text = neuron.to_swc()
    assert isinstance(text, str)
    assert text.startswith("# Copyright")  # the header comments are kept
    rows = samples(text)
    assert len(rows) == 847
    nodes = neuron.nodes
    for i, t, x, y, z, r, _ in rows:
        node = nodes[i]
        assert node.type == t and node.radius == r and tuple(node.position) == (x, y, z)
    links = {(min(i, p), max(i, p)) for i, _, _, _, _, _, p in rows if p != -1}
    assert links == set(neuron.links)
    data, report = neuron.export_bytes("swc")
    assert data.decode() == text and report.format == "swc"


def test_round_trip_keeps_types_radii_and_positions(client, neuron):
    text = neuron.to_swc()
    copy = client.from_swc(text, name="neuron copy")
    try:
        assert copy.name == "neuron copy"
        assert copy.import_report.format == "swc" and copy.import_report.nodes == 847
        assert copy.snapshot().same_as(neuron.snapshot())
        assert copy.info().types == NEURON_TYPES
        assert copy.to_swc() == text
    finally:
        copy.close()


def test_round_trip_after_an_edit(client, neuron):
    original = neuron.to_swc()
    tip = next(n for n in neuron.nodes.values() if n.kind == "leaf" and n.type == 3)
    neuron.set_type(nodes=[tip.id], type="apical_dendrite")
    neuron.set_radius(nodes=[tip.id], value=0.75)
    text = neuron.to_swc()
    assert text != original
    copy = client.from_swc(text.encode())  # bytes too
    try:
        node = copy.nodes[tip.id]
        assert node.type == 4 and node.type_name == "apical_dendrite" and node.radius == 0.75
        assert copy.snapshot().same_as(neuron.snapshot())
        assert copy.info().types == {1: 3, 2: 211, 3: 421, 4: 212}
        assert copy.name == "untitled"
    finally:
        copy.close()
    assert neuron.to_swc(revision=0) == original  # a past revision


def test_from_swc_of_a_small_text(client):
    text = ("# a soma and two neurites\n"
            "1 1 0 0 0 2.5 -1\n"
            "2 3 0 5 0 0.5 1\n"
            "3 3 0 10 0 0.25 2\n"
            "4 2 5 0 0 0.75 1\n")
    doc = client.from_swc(text, name="tiny")
    try:
        assert sorted(doc.nodes) == [1, 2, 3, 4]
        assert set(doc.links) == {(1, 2), (2, 3), (1, 4)}
        assert [doc.nodes[i].type for i in (1, 2, 3, 4)] == [1, 3, 3, 2]
        assert [doc.nodes[i].radius for i in (1, 2, 3, 4)] == [2.5, 0.5, 0.25, 0.75]
        assert doc.nodes[3].position == (0.0, 10.0, 0.0)
        assert sorted(samples(doc.to_swc())) == samples(text)  # parents before children
        assert doc.to_swc().startswith("# a soma and two neurites")
    finally:
        doc.close()


def test_from_swc_refuses_malformed_text(client):
    before = len(client.documents())
    with pytest.raises(skeletonlab.InvalidArgument) as e:
        client.from_swc("1 1 0 0 0 1 -1\n2 3 0 nan 0 1 1\n")
    assert e.value.line == 2
    assert len(client.documents()) == before  # nothing was created
    with pytest.raises(skeletonlab.InvalidArgument, match="str or bytes"):
        client.from_swc(42)
