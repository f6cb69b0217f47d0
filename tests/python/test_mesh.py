"""Meshes through the Python API: upload, attach, download, the mesh
operations (fix-external, recenter, estimate-radii, align-to-mesh, move with
keep_inside), the check with a mesh, and extraction from a real mesh."""

import time

import pytest

import skeletonlab
from conftest import data_path, expect_replica_matches_server


def box_off(lo, hi, step=0.25):
    """A closed, outward-oriented box mesh in OFF, each face a grid of
    squares of side about `step` split into two triangles."""
    index, vertices, triangles = {}, [], []

    def vertex(p):
        key = tuple(round(c, 9) for c in p)
        if key not in index:
            index[key] = len(vertices)
            vertices.append(key)
        return index[key]

    for axis in range(3):
        u_axis, v_axis = (axis + 1) % 3, (axis + 2) % 3
        nu = max(1, round((hi[u_axis] - lo[u_axis]) / step))
        nv = max(1, round((hi[v_axis] - lo[v_axis]) / step))
        for side, w in ((0, lo[axis]), (1, hi[axis])):
            def at(i, j):
                p = [0.0, 0.0, 0.0]
                p[axis] = w
                p[u_axis] = lo[u_axis] + (hi[u_axis] - lo[u_axis]) * i / nu
                p[v_axis] = lo[v_axis] + (hi[v_axis] - lo[v_axis]) * j / nv
                return vertex(p)
            for i in range(nu):
                for j in range(nv):
                    a, b, c, d = at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)
                    # (u, v, axis) is right-handed: counter-clockwise seen from +axis.
                    quad = (a, b, c, d) if side == 1 else (a, d, c, b)
                    triangles += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    lines = ["OFF", f"{len(vertices)} {len(triangles)} 0"]
    lines += [f"{x} {y} {z}" for x, y, z in vertices]
    lines += [f"3 {a} {b} {c}" for a, b, c in triangles]
    return "\n".join(lines) + "\n"


@pytest.fixture
def box_path(tmp_path):
    """A long box around the x axis: [-0.5, 10.5] x [-1, 1] x [-1, 1]."""
    path = tmp_path / "box.off"
    path.write_text(box_off((-0.5, -1.0, -1.0), (10.5, 1.0, 1.0)))
    return path


def offset_chain(client, name, y=0.5, outside=None):
    """A chain 0..10 along x at height y (node `outside` pushed out to y=1.5)."""
    nodes = [(i, (float(i), 1.5 if i == outside else y, 0.0), 0.1) for i in range(11)]
    links = [(i, i + 1) for i in range(10)]
    return client.create(name, nodes=nodes, links=links)


def test_upload_is_content_addressed_and_downloadable(client, box_path, tmp_path):
    mesh = client.upload_mesh(box_path)
    # 44 x 8 squares on the 4 long faces, 8 x 8 on the 2 ends, two triangles each.
    assert mesh.faces == 2 * (4 * 44 * 8 + 2 * 8 * 8)
    assert mesh.vertices == mesh.faces // 2 + 2  # a closed genus-0 triangle mesh
    assert mesh.closed and mesh.manifold and mesh.components == 1
    assert mesh.name.startswith("box")
    assert mesh.bounds_min == (-0.5, -1.0, -1.0) and mesh.bounds_max == (10.5, 1.0, 1.0)
    copy = tmp_path / "same.off"
    copy.write_bytes(box_path.read_bytes())
    assert client.upload_mesh(copy).id == mesh.id
    assert client.mesh(mesh.id) == mesh
    data = client.download_mesh(mesh)
    assert len(data.vertices) == mesh.vertices and len(data.faces) == mesh.faces
    assert (10.5, 1.0, 1.0) in data.vertices
    with pytest.raises(skeletonlab.NotFound):
        client.mesh("0000")


def test_bad_meshes(client):
    with pytest.raises(skeletonlab.InvalidArgument):
        client.upload_mesh(data_path("meshes", "garbage.off"))
    with pytest.raises(skeletonlab.InvalidArgument):
        client.upload_mesh(data_path("meshes", "truncated.off"))
    open_cube = client.upload_mesh(data_path("meshes", "open_cube.off"))
    assert not open_cube.closed


def test_attach_and_detach(client, box_path):
    with offset_chain(client, "attach") as doc:
        assert doc.mesh() is None
        mesh = doc.attach_mesh(box_path)
        assert doc.info().mesh == mesh.id and doc.mesh() == mesh
        data = client.download_mesh(document=doc)
        assert data.mesh.id == mesh.id
        doc.detach_mesh()
        assert doc.mesh() is None


def test_check_with_and_without_mesh(client, box_path):
    with offset_chain(client, "check", outside=5) as doc:
        report = doc.check()
        assert report.nodes == 11 and report.links == 10 and report.components == 1
        assert report.kinds.leaf == 2 and report.kinds.joint == 9
        assert report.leaf_ending_branches == 1 and report.ring_branches == 0
        assert report.total_length > 10.0
        assert not report.has_mesh and report.centeredness == -1
        doc.attach_mesh(box_path)
        report = doc.check()
        assert report.has_mesh
        assert report.nodes_outside == 1 and report.outside_nodes == [5]
        assert report.to_dict()["nodes_outside"] == 1


def test_fix_external(client, box_path):
    with offset_chain(client, "fix", outside=5) as doc:
        doc.attach_mesh(box_path)
        r = doc.fix_external()
        assert r.changed == [5]
        assert doc.nodes[5].position.y < 1.0
        assert doc.check().nodes_outside == 0
        expect_replica_matches_server(doc)


def test_move_keep_inside(client, box_path):
    with offset_chain(client, "keep") as doc:
        doc.attach_mesh(box_path)
        with pytest.raises(skeletonlab.FailedPrecondition) as info:
            doc.move(nodes=[5], translation=(0, 5, 0), keep_inside=True)
        assert info.value.reason == "WOULD_LEAVE_MESH"
        doc.move(nodes=[5], translation=(0, 0.2, 0), keep_inside=True)
        assert doc.nodes[5].position.y == pytest.approx(0.7)


def test_estimate_radii(client, box_path):
    with offset_chain(client, "radii") as doc:
        doc.attach_mesh(box_path)
        doc.estimate_radii(nodes=[5])
        assert doc.nodes[5].radius == pytest.approx(0.5)  # the face y = 1
        assert doc.nodes[4].radius == pytest.approx(0.1)  # not asked for
        doc.estimate_radii()
        assert doc.nodes[0].radius == pytest.approx(0.5)
        expect_replica_matches_server(doc)


@pytest.mark.parametrize("method", ["iterative", "ellipse_fit", "sqem", "cutting_plane"])
def test_recenter(client, box_path, method):
    with offset_chain(client, f"recenter-{method}") as doc:
        doc.attach_mesh(box_path)
        passes = {"iterations": 12} if method == "iterative" else {}  # converges by passes
        r = doc.recenter(method=method, nodes=list(range(2, 9)), **passes)
        assert r.committed and r.report.op == "recenter"
        for i in range(2, 9):
            if i in r.report.nodes:
                continue  # reported as without an answer
            assert abs(doc.nodes[i].position.y) < 0.1, (method, doc.nodes[i])
            assert abs(doc.nodes[i].position.z) < 0.1, (method, doc.nodes[i])
        assert len(r.report.nodes) < 7
        assert doc.nodes[0].position.y == 0.5  # not asked for
        expect_replica_matches_server(doc)


def test_recenter_with_progress(client, box_path):
    with offset_chain(client, "recenter-progress") as doc:
        doc.attach_mesh(box_path)
        events = []
        r = doc.recenter(method="iterative", rays=8, iterations=2, progress=events.append)
        assert r.committed
        assert events and all(isinstance(e, skeletonlab.Progress) for e in events)


def test_align_to_mesh(client, box_path):
    nodes = [(i, (100.0, 100.0 + 0.1 * i, 100.0), 0.01) for i in range(11)]  # along y, small
    links = [(i, i + 1) for i in range(10)]
    with client.create("align", nodes=nodes, links=links) as doc:
        doc.attach_mesh(box_path)
        doc.align_to_mesh()
        xs = [n.position.x for n in doc.nodes.values()]
        centroid = [sum(n.position[k] for n in doc.nodes.values()) / 11 for k in range(3)]
        assert centroid == pytest.approx([5.0, 0.0, 0.0], abs=1e-6)
        assert max(xs) - min(xs) > 5.0  # its long axis is now the box's
        expect_replica_matches_server(doc)


def test_mesh_operations_need_a_closed_mesh(client):
    open_cube = client.upload_mesh(data_path("meshes", "open_cube.off"))
    with offset_chain(client, "open") as doc:
        doc.attach_mesh(open_cube)
        with pytest.raises(skeletonlab.FailedPrecondition):
            doc.fix_external()


def test_extract_from_a_real_mesh(client):
    progress = []
    start = time.monotonic()
    doc = client.extract(data_path("meshes", "cactus.off"), name="cactus",
                         progress=progress.append)
    seconds = time.monotonic() - start
    print(f"extraction of cactus.off: {seconds:.1f} s, {len(doc.nodes)} nodes")
    with doc:
        assert doc.name == "cactus"
        assert len(doc.nodes) > 20 and doc.info().components == 1
        assert doc.import_report.nodes == len(doc.nodes)
        assert doc.mesh() is not None and doc.mesh().closed
        assert all(n.radius > 0 for n in doc.nodes.values())
        assert progress and all(-1 <= p.fraction <= 1 for p in progress)
        assert doc.check().nodes_outside <= len(doc.nodes) // 10


def test_extract_is_cancelled_by_the_progress_callback(client):
    before = len(client.documents())

    def stop(progress):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        client.extract(data_path("meshes", "octopus.off"), progress=stop)
    time.sleep(0.5)
    assert len(client.documents()) == before


def test_extract_refuses_an_open_mesh(client):
    with pytest.raises(skeletonlab.FailedPrecondition):
        client.extract(data_path("meshes", "open_cube.off"))


def test_extract_refuses_unknown_parameters(client):
    with pytest.raises(skeletonlab.InvalidArgument):
        client.extract("0000", max_iteration=5)
