"""skeletonlab mesh upload / attach / detach / info, check with a mesh, the
mesh operations (fix-external, estimate-radii, recenter, align-to-mesh) and
extract, against a real server. Every call asserts the real behaviour: an
UNIMPLEMENTED answer fails like any other."""
import json
import signal
import subprocess
import time

import pytest

from conftest import CLI, data


def ok(cli, *args, **kw):
    r = cli.run(*args, **kw)
    assert r.rc == 0, repr(r)
    return r.json


# A chain inside the unit cube [0, 1]^3, with node 2 outside it.
CUBE_SKEL = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
3
0 0.2 0.5 0.5 0.1 1 1
1 0.5 0.5 0.5 0.1 2 0 2
2 1.3 0.5 0.5 0.1 1 1
"""


@pytest.fixture
def cube_doc(cli):
    doc = cli.ok("import", cli.write("cube.skel", CUBE_SKEL))["document"]
    j = ok(cli, "mesh", "attach", doc, data("meshes", "quad_cube.obj"))
    return doc, j["mesh"]


def test_mesh_upload(cli):
    j = ok(cli, "mesh", "upload", data("meshes", "cactus.off"))
    for key in ("mesh", "vertices", "faces", "closed"):
        assert key in j
    assert (j["vertices"], j["faces"], j["closed"]) == (5261, 10518, True)
    assert j["name"].startswith("cactus")
    # Content-addressed: the same bytes give the same id.
    assert ok(cli, "mesh", "upload", data("meshes", "cactus.off"))["mesh"] == j["mesh"]
    info = ok(cli, "mesh", "info", j["mesh"])
    assert (info["mesh"], info["faces"]) == (j["mesh"], 10518)


def test_mesh_upload_quads_and_open_meshes(cli):
    j = ok(cli, "mesh", "upload", data("meshes", "quad_cube.obj"))
    assert (j["vertices"], j["faces"], j["closed"], j["manifold"]) == (8, 12, True, True)
    assert j["bounds_min"] == [0, 0, 0] and j["bounds_max"] == [1, 1, 1]
    j = ok(cli, "mesh", "upload", data("meshes", "open_cube.off"))
    assert j["closed"] is False


def test_mesh_upload_refusals(cli):
    r = cli.run("mesh", "upload", data("meshes", "garbage.off"))
    assert r.rc == 1 and r.json["error"]["code"] == "INVALID_ARGUMENT", repr(r)
    r = cli.run("mesh", "upload", data("meshes", "truncated.off"))
    assert r.rc == 1 and r.json["error"]["code"] == "INVALID_ARGUMENT", repr(r)
    cli.usage("mesh", "upload", data("meshes", "no-such-mesh.off"))
    cli.usage("mesh", "attach", "doc", "not-a-file-nor-an-id!")


# A tetrahedron no other test uploads, so that its id names no stored mesh.
TETRA_OFF = """OFF
4 4 0
0 0 0
2 0 0
0 3 0
0 0 4
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
"""


def test_mesh_info_of_a_file_stores_nothing(cli):
    path = cli.write("tetra-info.off", TETRA_OFF)
    j = ok(cli, "mesh", "info", path)
    assert j["stored"] is False and j["file"] == path
    assert (j["vertices"], j["faces"], j["components"]) == (4, 4, 1)
    assert (j["closed"], j["manifold"]) == (True, True)
    assert j["bounds_min"] == [0, 0, 0] and j["bounds_max"] == [2, 3, 4]
    # Described, not stored: its id is unknown to the server.
    r = cli.run("mesh", "info", j["mesh"])
    assert r.rc == 1 and r.json["error"]["code"] == "NOT_FOUND", repr(r)
    # An open mesh says what that means; the text names the box.
    r = cli.run("mesh", "info", data("meshes", "open_cube.off"), json_out=False)
    assert r.rc == 0, repr(r)
    assert "12 triangles" not in r.out and "10 triangles" in r.out, r.out
    assert "open, manifold" in r.out or "open, non-manifold" in r.out, r.out
    assert "the mesh is open: inside/outside is not defined" in r.out, r.out
    assert "bounding box (0, 0, 0) to (1, 1, 1)" in r.out, r.out
    assert "not stored" in r.out, r.out
    # A stored mesh's text gives its box too, and its JSON says stored.
    stored = ok(cli, "mesh", "upload", data("meshes", "quad_cube.obj"))
    assert ok(cli, "mesh", "info", stored["mesh"])["stored"] is True
    r = cli.run("mesh", "info", stored["mesh"], json_out=False)
    assert "bounding box (0, 0, 0) to (1, 1, 1)" in r.out, r.out
    # A malformed file is refused by the server, and nothing is stored.
    r = cli.run("mesh", "info", data("meshes", "garbage.off"))
    assert r.rc == 1 and r.json["error"]["code"] == "INVALID_ARGUMENT", repr(r)
    # Neither a file nor an id: the server's NOT_FOUND, as for any unknown id.
    r = cli.run("mesh", "info", "0123456789abcdef")
    assert r.rc == 1 and r.json["error"]["code"] == "NOT_FOUND", repr(r)


def test_mesh_attach_detach(cli, cube_doc):
    doc, mesh = cube_doc
    assert cli.ok("info", doc)["mesh"] == mesh
    assert ok(cli, "mesh", "info", "--document", doc)["mesh"] == mesh
    j = ok(cli, "mesh", "attach", doc, mesh)  # by id
    assert (j["mesh"], j["document"], j["closed"]) == (mesh, doc, True)
    assert ok(cli, "mesh", "detach", doc) == {"document": doc, "mesh": None}
    assert cli.ok("info", doc)["mesh"] is None
    r = cli.run("mesh", "attach", doc, "0123456789abcdef")
    assert r.rc == 1 and r.json["error"]["code"] == "NOT_FOUND", repr(r)


def test_check_with_mesh(cli, cube_doc):
    doc, _ = cube_doc
    j = ok(cli, "check", doc)
    assert j["has_mesh"] is True
    assert j["nodes_outside"] == 1 and j["outside_nodes"] == [2]
    assert isinstance(j["centeredness"], float)


def test_check_with_an_open_mesh(cli):
    """An open mesh is still a mesh: the distances to its surface are
    measured, inside/outside is said to be undefined, never "no mesh"."""
    doc = cli.ok("import", cli.write("cube-open.skel", CUBE_SKEL))["document"]
    ok(cli, "mesh", "attach", doc, data("meshes", "open_cube.off"))
    j = ok(cli, "check", doc)
    assert j["mesh_attached"] is True and j["mesh_closed"] is False
    assert j["has_mesh"] is False and j["nodes_outside"] is None
    # By hand: node 0 (0.2, .5, .5) is 0.2 from the face x = 0, node 1 at the
    # centre 0.5 from five faces (the top z = 1 is missing), node 2 (1.3, .5,
    # .5) 0.3 from the face x = 1.
    d = j["surface_distance"]
    assert d["mean"] == pytest.approx(1.0 / 3, abs=1e-6)
    assert d["max"] == pytest.approx(0.5, abs=1e-6) and d["farthest_node"] == 1
    # Planes across the chain cut the open cube in open curves: nothing to
    # measure centring on.
    assert j["centeredness"] is None and j["centeredness_nodes"] == 0
    r = cli.run("check", doc, json_out=False)
    assert r.rc == 0, repr(r)
    assert "the mesh is open: inside/outside is not defined" in r.out, r.out
    assert "no mesh" not in r.out, r.out
    assert "mean 0.333333, largest 0.5 (node 1)" in r.out, r.out
    # With a closed mesh the same figures, and the outside node.
    closed = cli.ok("import", cli.write("cube-closed.skel", CUBE_SKEL))["document"]
    ok(cli, "mesh", "attach", closed, data("meshes", "quad_cube.obj"))
    j = ok(cli, "check", closed)
    assert (j["mesh_attached"], j["mesh_closed"], j["nodes_outside"]) == (True, True, 1)
    assert j["surface_distance"]["farthest_node"] == 1
    # Without a mesh: nulls and "no mesh".
    bare = cli.ok("import", cli.write("cube-bare.skel", CUBE_SKEL))["document"]
    j = ok(cli, "check", bare)
    assert (j["mesh_attached"], j["surface_distance"], j["nodes_outside"]) == (False, None, None)
    assert "no mesh" in cli.run("check", bare, json_out=False).out


def test_fix_external(cli, cube_doc):
    doc, _ = cube_doc
    j = ok(cli, "apply", doc, "fix-external")
    assert j["changed"] == [2]
    assert ok(cli, "check", doc)["nodes_outside"] == 0
    r = cli.run("watch", doc, "--count", "1", "--skeleton", "--only", "snapshot")
    n = {x["id"]: x for x in json.loads(r.out.splitlines()[0])["skeleton"]["nodes"]}
    assert 0.99 < n[2]["x"] < 1.0


def test_estimate_radii(cli, cube_doc):
    doc, _ = cube_doc
    j = ok(cli, "apply", doc, "estimate-radii", "--nodes", "1")
    assert j["changed"] == [1]
    r = cli.run("watch", doc, "--count", "1", "--skeleton", "--only", "snapshot")
    n = {x["id"]: x for x in json.loads(r.out.splitlines()[0])["skeleton"]["nodes"]}
    assert n[1]["radius"] == pytest.approx(0.5, abs=1e-6)


def test_recenter_and_align(cli, cube_doc):
    doc, _ = cube_doc
    ok(cli, "apply", doc, "fix-external")
    j = ok(cli, "apply", doc, "recenter", "--method", "iterative", "--rays", "8")
    assert j["report"]["op"] == "recenter"
    j = ok(cli, "apply", doc, "align-to-mesh")
    assert j["report"]["op"] == "align-to-mesh"


def test_recenter_reports_progress_per_batch_of_nodes(cli, cube_doc):
    """Recenter says how far it is as it goes, not one "command 1 of 1"."""
    doc, _ = cube_doc
    ok(cli, "apply", doc, "fix-external")
    ok(cli, "apply", doc, "resample", "--branch", "0-1", "--count", "400")
    r = cli.run("apply", doc, "recenter", "--method", "iterative", "--rays", "8",
                "--iterations", "2")
    assert r.rc == 0, repr(r)
    events = [json.loads(line)["progress"] for line in r.err.splitlines() if line.strip()]
    nodes = [e for e in events if "node" in e["message"]]
    assert len(nodes) >= 4, r.err
    fractions = [e["fraction"] for e in events]
    assert all(b >= a for a, b in zip(fractions, fractions[1:])), fractions
    assert any(e["message"].startswith("pass 2") for e in nodes), r.err
    assert 0.4 < max(fractions) < 1.0 + 1e-9


def test_mesh_operation_on_open_mesh_is_refused(cli):
    doc = cli.ok("import", cli.write("cube2.skel", CUBE_SKEL))["document"]
    ok(cli, "mesh", "attach", doc, data("meshes", "open_cube.off"))
    r = cli.run("apply", doc, "fix-external")
    assert r.rc == 1, repr(r)
    err = r.json["error"]
    assert err["code"] == "FAILED_PRECONDITION" and err["reason"] == "MESH_NOT_CLOSED", repr(r)


def test_extract(cli):
    r = cli.run("extract", data("meshes", "elephant.off"), "--name", "elephant", timeout=900)
    assert r.rc == 0, repr(r)
    j = r.json
    for key in ("document", "revision", "nodes", "links", "components", "report"):
        assert key in j
    # Progress that moves: with --json, one JSON object per step on stderr,
    # its fraction never going back, through most of the way (the steps to
    # convergence are far fewer than the 500-step cap, which once kept the
    # figure at 0%).
    events = [json.loads(line)["progress"] for line in r.err.splitlines() if line.strip()]
    contracting = [e["fraction"] for e in events if e["stage"] == "contracting"]
    assert len(contracting) >= 5, r.err
    assert all(b >= a for a, b in zip(contracting, contracting[1:])), contracting
    assert contracting[-1] > 0.8 and len({int(f * 10) for f in contracting}) >= 4, contracting
    assert all("step" in e["message"] for e in events if e["stage"] == "contracting")
    assert j["name"] == "elephant" and j["nodes"] > 10 and j["components"] == 1
    info = cli.ok("info", j["document"])
    assert info["mesh"] == j["mesh"]
    assert info["loops"] == 3  # elephant.off has genus 3


def test_extract_ctrl_c_creates_nothing(cli):
    before = len(cli.ok("list")["documents"])
    p = subprocess.Popen([CLI, "--server", cli.address, "--json", "extract",
                          data("meshes", "octopus.off")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Wait for the first progress line (a JSON object with --json), then
    # press Ctrl-C.
    line = p.stderr.readline()
    if not line.startswith('{"progress":'):
        out, err = p.communicate(timeout=600)
        pytest.fail("no progress line from extract (exit %s): %s %s %s"
                    % (p.returncode, line, err, out))
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "nothing was committed" in err
    time.sleep(0.5)
    assert len(cli.ok("list")["documents"]) == before
