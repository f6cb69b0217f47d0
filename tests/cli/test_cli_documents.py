"""skeletonlab import, export, list, info, check, create, rename, delete and
health against a real server, with --json keys and values, and the exit
statuses of usage errors and refusals."""
import json
import os
import re

from conftest import SMALL_SKEL, data

KIND_KEYS = {"leaf", "joint", "branching", "articulation", "isolated"}


def test_health(cli):
    j = cli.ok("health")
    assert j["status"] == "SERVING"
    r = cli.run("health", json_out=False)
    assert r.rc == 0 and "SERVING" in r.out


def test_health_of_a_server_that_is_not_there(cli):
    from conftest import free_port
    address = "127.0.0.1:%d" % free_port()
    r = cli.run("--server", address, "--timeout", "2", "health", server=False)
    assert r.rc == 1, repr(r)
    assert r.json["error"]["code"] in ("UNAVAILABLE", "DEADLINE_EXCEEDED")
    assert address in r.err and "hint:" in r.err


def test_server_from_environment(cli):
    r = cli.run("health", server=False, env={"SKELETONLAB_SERVER": cli.address})
    assert r.rc == 0, repr(r)
    assert r.json["status"] == "SERVING"


def test_import_reports_counts_and_report(cli):
    path = cli.write("import.skel", SMALL_SKEL)
    j = cli.ok("import", path, "--name", "imported")
    for key in ("document", "revision", "nodes", "links", "components", "report"):
        assert key in j
    assert isinstance(j["document"], str) and j["document"]
    assert j["name"] == "imported"
    assert j["revision"] == 0
    assert (j["nodes"], j["links"], j["components"]) == (7, 6, 1)
    assert j["report"]["format"] == "skel"
    assert (j["report"]["nodes"], j["report"]["links"]) == (7, 6)
    assert isinstance(j["report"]["repairs"], list)


def test_import_real_files_with_quirks(cli):
    # cactus.skel: header typo "D Cx ..." and links listed from both ends.
    j = cli.ok("import", data("skeletons", "cactus.skel"))
    assert (j["nodes"], j["links"]) == (180, 179)
    assert j["name"] == "cactus"
    j = cli.ok("import", data("skeletons", "neuron.swc"), "--format", "swc")
    assert j["report"]["format"] == "swc"
    assert j["nodes"] == 847


def test_import_human_output(cli):
    r = cli.run("import", data("skeletons", "dino.skel"), json_out=False)
    assert r.rc == 0, repr(r)
    assert re.search(r"imported .*dino\.skel as document \S+ \"dino\" at revision 0: 199 nodes, "
                     r"198 links, 1 component", r.out), r.out


def test_import_malformed_file_is_refused_with_its_line(cli):
    path = cli.write("bad.skel", "ID Cx Cy Cz RADIUS\n2\n0 0 0 0 0.1 1 1\n1 nan 0 0 0.1 1 0\n")
    err, r = cli.refused("import", path, code="INVALID_ARGUMENT")
    assert err["line"] == 4, repr(r)
    assert "line: 4" in r.err


def test_import_usage_errors(cli):
    r = cli.usage("import", os.path.join(cli.tmp, "does-not-exist.skel"))
    assert "cannot read" in r.err
    cli.usage("import")
    r = cli.usage("import", data("skeletons", "dino.skel"), "--format", "nope")
    assert "skel" in r.err  # lists the formats
    cli.usage("import", data("skeletons", "dino.skel"), "--weld-tolerance", "abc")
    cli.usage("import", data("skeletons", "dino.skel"), "--bogus")


def test_info_keys_and_values(cli, small_doc):
    j = cli.ok("info", small_doc)
    for key in ("id", "name", "revision", "nodes", "links", "components", "branches", "loops",
                "kinds", "mesh"):
        assert key in j
    assert j["id"] == small_doc and j["name"] == "small"
    assert (j["revision"], j["nodes"], j["links"], j["components"]) == (0, 7, 6, 1)
    assert j["branches"] == 5 and j["loops"] == 0
    assert set(j["kinds"]) == KIND_KEYS
    assert j["kinds"] == {"leaf": 4, "joint": 1, "branching": 2, "articulation": 0, "isolated": 0}
    assert j["mesh"] is None
    assert j["owner"] == "local" and j["role"] == "owner"


def test_info_of_a_past_revision(cli, small_doc):
    cli.ok("apply", small_doc, "remove", "--nodes", "5")
    cli.ok("apply", small_doc, "remove", "--nodes", "6")
    now = cli.ok("info", small_doc)
    assert (now["revision"], now["nodes"]) == (2, 5)
    past = cli.ok("info", small_doc, "--revision", "1")
    assert (past["revision"], past["nodes"]) == (1, 6)
    # Revision 0 is the document as created.
    first = cli.ok("info", small_doc, "--revision", "0")
    assert (first["revision"], first["nodes"]) == (0, 7)
    cli.refused("info", small_doc, "--revision", "9", code="NOT_FOUND")


def test_info_unknown_document(cli):
    err, r = cli.refused("info", "nosuchdoc", code="NOT_FOUND")
    assert "nosuchdoc" in err["message"]
    assert "skeletonlab list" in r.err  # says what to do


def test_info_human(cli, small_doc):
    r = cli.run("info", small_doc, json_out=False)
    assert r.rc == 0
    assert re.search(r"nodes\s+7 \(leaf 4, joint 1, branching 2", r.out), r.out
    assert re.search(r"mesh\s+none", r.out)


def test_list(cli, small_doc):
    j = cli.ok("list")
    assert isinstance(j["documents"], list)
    mine = [d for d in j["documents"] if d["id"] == small_doc]
    assert len(mine) == 1
    d = mine[0]
    assert {"id", "name", "revision", "nodes"} <= set(d)
    assert (d["name"], d["revision"], d["nodes"]) == ("small", 0, 7)
    r = cli.run("list", json_out=False)
    assert r.rc == 0 and small_doc in r.out and "NAME" in r.out


def test_list_is_per_user_visible(cli, small_doc):
    # Without authentication every user sees every document.
    ids = [d["id"] for d in cli.ok("list", user="bob")["documents"]]
    assert small_doc in ids


def test_check_without_mesh(cli, small_doc):
    j = cli.ok("check", small_doc)
    for key in ("nodes_outside", "spurious_candidates", "components", "kinds", "branches",
                "loops", "zero_radii", "non_finite_radii", "duplicate_positions", "total_length",
                "centeredness", "intersecting_leaf_balls"):
        assert key in j
    assert j["revision"] == 0
    assert (j["nodes"], j["links"], j["components"], j["loops"]) == (7, 6, 1, 0)
    assert j["has_mesh"] is False
    assert j["nodes_outside"] is None and j["centeredness"] is None
    assert j["branches"] == {"leaf_ending": 4, "internal": 1, "looping": 0, "ring": 0}
    assert j["kinds"]["leaf"] == 4
    # Total length: 0-1, 1-2, 2-4, 4-5 are 1 long; 1-3 and 4-6 are 1 long.
    assert abs(j["total_length"] - 6.0) < 1e-9
    assert j["zero_radii"] == 0 and j["duplicate_positions"] == 0
    # Every branch here has ends 1 apart with radii 0.2: none is spurious.
    assert j["spurious_candidates"] == 0 and j["spurious_branches"] == []


def test_check_finds_spurious_and_zero_radii(cli):
    # A branching node 1 with a short leaf 3 whose ball reaches it.
    skel = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
5
0 0 0 0 0.3 1 1
1 1 0 0 0.3 3 0 2 3
2 2 0 0 0.3 1 1
3 1 0.2 0 0 1 1
4 1 0.2 0 0.1 0
"""
    doc = cli.ok("import", cli.write("spurious.skel", skel))["document"]
    j = cli.ok("check", doc)
    assert j["zero_radii"] == 1
    assert j["kinds"]["isolated"] == 1
    assert j["components"] == 2
    assert [1, 3] in j["spurious_branches"]
    assert j["spurious_candidates"] == len(j["spurious_branches"])
    assert j["duplicate_positions"] >= 1  # 3 and 4 share a position
    r = cli.run("check", doc, json_out=False)
    assert r.rc == 0 and "spurious candidates" in r.out


def test_export_formats(cli, small_doc, tmp_path):
    out = str(tmp_path / "small.swc")
    j = cli.ok("export", small_doc, out)
    assert {"path", "nodes", "links", "lost"} <= set(j)
    assert j["path"] == out and j["format"] == "swc"
    assert (j["nodes"], j["links"]) == (7, 6)
    assert isinstance(j["lost"], list)
    text = open(out).read()
    assert len([l for l in text.splitlines() if l.strip() and not l.startswith("#")]) == 7
    # .cg cannot hold radii: the export says so.
    j = cli.ok("export", small_doc, str(tmp_path / "small.cg"))
    assert j["format"] == "cg"
    assert any("radi" in x for x in j["lost"]), j
    # An exported file imports back to the same counts.
    back = cli.ok("import", out)
    assert (back["nodes"], back["links"]) == (7, 6)


def test_export_json_to_stdout_and_past_revision(cli, small_doc):
    cli.ok("apply", small_doc, "remove", "--nodes", "5")
    cli.ok("apply", small_doc, "remove", "--nodes", "6")
    r = cli.run("export", small_doc, "-", "--revision", "1", json_out=False)
    assert r.rc == 0, repr(r)
    doc = json.loads(r.out)
    assert len(doc["nodes"]) == 6, json.dumps(doc)[:300]
    r = cli.run("export", small_doc, "-", "--format", "json", json_out=False)
    assert r.rc == 0
    assert len(r.out) > 0


def test_export_usage_errors(cli, small_doc, tmp_path):
    r = cli.usage("export", small_doc, str(tmp_path / "noextension"))
    assert "--format" in r.err
    cli.usage("export", small_doc, "-")  # --json and stdout
    cli.usage("export", small_doc)
    err, r = cli.refused("export", "nosuchdoc", str(tmp_path / "x.json"), code="NOT_FOUND")
    assert not os.path.exists(str(tmp_path / "x.json"))


def test_create_rename_delete(cli):
    j = cli.ok("create", "--name", "blank")
    doc = j["document"]
    assert (j["name"], j["revision"], j["nodes"], j["links"]) == ("blank", 0, 0, 0)
    j = cli.ok("rename", doc, "renamed")
    assert j["name"] == "renamed" and j["revision"] == 0
    assert cli.ok("info", doc)["name"] == "renamed"
    # The first node of an empty document has no anchor.
    a = cli.ok("apply", doc, "add-node", "--position", "1,2,3", "--radius", "0.5")
    assert a["revision"] == 1 and len(a["added"]) == 1
    err, r = cli.refused("apply", doc, "add-node", "--position", "0,0,0",
                         code="FAILED_PRECONDITION")
    assert err["reason"] == "NOT_EMPTY"
    assert cli.ok("delete", doc) == {"deleted": doc}
    cli.refused("info", doc, code="NOT_FOUND")


def test_usage_errors_exit_2(cli):
    cli.usage("nosuchcommand")
    cli.usage()  # no command
    cli.usage("info")  # missing DOC
    cli.usage("info", "a", "b")  # too many
    cli.usage("info", "x", "--revision", "minus")
    cli.usage("log", "x", "--limit")  # needs a value
    cli.usage("--timeout", "0", "list")
    cli.usage("mesh", "bogus")
    r = cli.usage("--tls-cert", "/nonexistent.pem", "--tls-key", "/nonexistent.key", "list")
    assert "cannot read" in r.err
    r = cli.usage("--tls-cert", "/nonexistent.pem", "list")
    assert "key" in r.err


def test_help_needs_no_server(cli):
    for args in (["--help"], ["help"], ["info", "--help"], ["apply", "--help"],
                 ["apply", "DOC", "move", "--help"], ["help", "run"], ["mesh", "upload", "--help"]):
        r = cli.run(*args, json_out=False, server=False,
                    env={"SKELETONLAB_SERVER": "127.0.0.1:1"})
        assert r.rc == 0, (args, repr(r))
        assert "usage: skeletonlab" in r.out
    r = cli.run("apply", "DOC", "move", "--help", json_out=False)
    for opt in ("--nodes", "--translation", "--keep-inside", "--expect-revision", "--dry-run",
                "--request-id"):
        assert opt in r.out


def test_version(cli):
    r = cli.run("--version", json_out=False, server=False)
    assert r.rc == 0 and r.out.startswith("skeletonlab ")
