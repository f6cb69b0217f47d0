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


def test_mesh_operation_on_open_mesh_is_refused(cli):
    doc = cli.ok("import", cli.write("cube2.skel", CUBE_SKEL))["document"]
    ok(cli, "mesh", "attach", doc, data("meshes", "open_cube.off"))
    r = cli.run("apply", doc, "fix-external")
    assert r.rc == 1, repr(r)
    err = r.json["error"]
    assert err["code"] == "FAILED_PRECONDITION" and err["reason"] == "MESH_NOT_CLOSED", repr(r)


def test_extract(cli):
    j = ok(cli, "extract", data("meshes", "elephant.off"), "--name", "elephant", timeout=900)
    for key in ("document", "revision", "nodes", "links", "components", "report"):
        assert key in j
    assert j["name"] == "elephant" and j["nodes"] > 10 and j["components"] == 1
    info = cli.ok("info", j["document"])
    assert info["mesh"] == j["mesh"]
    assert info["loops"] == 3  # elephant.off has genus 3


def test_extract_ctrl_c_creates_nothing(cli):
    before = len(cli.ok("list")["documents"])
    p = subprocess.Popen([CLI, "--server", cli.address, "--json", "extract",
                          data("meshes", "octopus.off")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Wait for the first progress line, then press Ctrl-C.
    line = p.stderr.readline()
    if not line.startswith("progress:"):
        out, err = p.communicate(timeout=600)
        pytest.fail("no progress line from extract (exit %s): %s %s %s"
                    % (p.returncode, line, err, out))
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "nothing was committed" in err
    time.sleep(0.5)
    assert len(cli.ok("list")["documents"]) == before
