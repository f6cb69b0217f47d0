"""skeletonlab apply (every node-mode and branch-mode operation, and the
refusals of the mesh operations without a mesh: docs/architecture.md,
"Operations"), undo, redo, log, restore, select, comment, comments, share and
run against a real server, with --json keys and values.

The test document (conftest.SMALL_SKEL), all radii 0.2:

       3 (1,1,0)
       |
  0 -- 1 -- 2 -- 4 -- 5        x = 0, 1, 2, 3, 4 on the x axis
                 |
                 6 (3,-1,0)
"""
import json
import math
import os
import signal
import subprocess
import time

import pytest

from conftest import CLI, SMALL_SKEL, skeleton_of


def nodes_of(cli, doc):
    """The document's nodes {id: node} and links {(a, b)}, from a watch snapshot."""
    return skeleton_of(cli, doc)


def close(a, b, eps=1e-9):
    return all(abs(x - y) <= eps for x, y in zip(a, b))


def pos(n):
    return (n["x"], n["y"], n["z"])


def assert_apply_keys(j):
    for key in ("revision", "added", "removed", "changed", "report"):
        assert key in j, j
    for key in ("op", "summary", "nodes", "branches", "values"):
        assert key in j["report"], j


# ---------------------------------------------------------------- node mode

def test_move(cli, small_doc):
    j = cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,0,1")
    assert_apply_keys(j)
    assert j["revision"] == 1 and j["committed"] is True
    assert (j["added"], j["removed"], j["changed"]) == ([], [], [5])
    assert j["report"]["op"] == "move"
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (4, 0, 1))


def test_add_node(cli, small_doc):
    j = cli.ok("apply", small_doc, "add-node", "--anchor", "5", "--position", "5,0,0")
    assert j["added"] == [7] and j["removed"] == []
    assert j["added_links"] == [[5, 7]]
    nodes, links = nodes_of(cli, small_doc)
    assert close(pos(nodes[7]), (5, 0, 0))
    assert nodes[7]["radius"] == pytest.approx(0.2)  # the anchor's
    assert (5, 7) in links


def test_transform(cli, small_doc):
    j = cli.ok("apply", small_doc, "transform", "--nodes", "5,6", "--axis", "0,0,1", "--degrees",
               "90", "--pivot", "3,0,0")
    assert sorted(j["changed"]) == [5, 6]
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (3, 1, 0), 1e-9)
    assert close(pos(nodes[6]), (4, 0, 0), 1e-9)


def test_set_radius(cli, small_doc):
    j = cli.ok("apply", small_doc, "set-radius", "--nodes", "0,3", "--mode", "scale", "--value", "2")
    assert sorted(j["changed"]) == [0, 3]
    nodes, _ = nodes_of(cli, small_doc)
    assert nodes[0]["radius"] == pytest.approx(0.4) and nodes[3]["radius"] == pytest.approx(0.4)
    err, r = cli.refused("apply", small_doc, "set-radius", "--nodes", "2", "--mode", "add",
                         "--value", "-1", code="INVALID_ARGUMENT")


def test_midpoint(cli, small_doc):
    j = cli.ok("apply", small_doc, "midpoint", "--nodes", "0,1")
    assert j["added"] == [7]
    assert j["removed_links"] == [[0, 1]]
    assert sorted(j["added_links"]) == [[0, 7], [1, 7]]
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[7]), (0.5, 0, 0))
    err, r = cli.refused("apply", small_doc, "midpoint", "--nodes", "0,5",
                         code="FAILED_PRECONDITION")
    assert err["reason"] == "NOT_LINKED"


def test_slide(cli, small_doc):
    j = cli.ok("apply", small_doc, "slide", "--node", "2", "--t", "0.25")
    assert j["changed"] == [2]
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[2]), (1.5, 0, 0))  # t = 0 at node 1, 1 at node 4
    err, r = cli.refused("apply", small_doc, "slide", "--node", "1", "--t", "0.5",
                         code="FAILED_PRECONDITION")
    assert err["reason"] == "NOT_A_JOINT" and err["nodes"] == [1]
    cli.refused("apply", small_doc, "slide", "--node", "2", "--t", "1.5", code="INVALID_ARGUMENT")


def test_remove_joint_leaf_and_branching(cli, small_doc):
    j = cli.ok("apply", small_doc, "remove", "--nodes", "2")
    assert j["removed"] == [2] and j["added_links"] == [[1, 4]]
    j = cli.ok("apply", small_doc, "remove", "--nodes", "1")  # DETACH: 0 and 3 go too
    assert sorted(j["removed"]) == [0, 1, 3]
    nodes, links = nodes_of(cli, small_doc)
    assert sorted(nodes) == [4, 5, 6]
    assert links == {(4, 5), (4, 6)}


def test_remove_transfer(cli, small_doc):
    j = cli.ok("apply", small_doc, "remove", "--nodes", "1", "--policy", "transfer", "--to", "2")
    assert j["removed"] == [1]
    _, links = nodes_of(cli, small_doc)
    assert {(0, 2), (2, 3), (2, 4)} <= links
    cli.usage("apply", small_doc, "remove", "--nodes", "1", "--policy", "transfer")


BRIDGE_SKEL = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
8
0 0 0 0 0.5 3 1 2 3
1 -2 0 0 0.4 3 0 4 5
2 2 0 0 0.4 3 0 6 7
3 0 1 0 0.2 1 0
4 -3 1 0 0.2 1 1
5 -3 -1 0 0.2 1 1
6 3 1 0 0.2 1 2
7 3 -1 0 0.2 1 2
"""


def test_remove_refused_would_split(cli, small_doc):
    # Removing the branching node 4 with DETACH keeps 0..3 and drops 5 and 6:
    # allowed. Removing 1 then 4 leaves 2 alone with nothing: check the refusal
    # names the node when the rest would split.
    cli.ok("apply", small_doc, "link", "--nodes", "3,6")  # a loop 1-2-4-6-3-1
    err, r = cli.refused("apply", small_doc, "unlink", "--nodes", "0,1", code="FAILED_PRECONDITION")
    assert err["reason"] == "WOULD_SPLIT"
    # Said once, by the server; no advice about removal policies for an unlink,
    # and no "command 0" for a request of one command.
    assert r.err.count("split") == 1 and "--policy" not in r.err, r.err
    assert "command 0" not in r.err and "command 1" not in r.err, r.err
    # A bridge: branching node 0 (with leaf 3) joins branching nodes 1 (leaves
    # 4, 5) and 2 (leaves 6, 7). Removing 0 with its links detached would part 1 from 2:
    # the message says so once, and the hint says how to transfer instead.
    bridge = cli.ok("import", cli.write("bridge.skel", BRIDGE_SKEL))["document"]
    err, r = cli.refused("apply", bridge, "remove", "--nodes", "0", code="FAILED_PRECONDITION")
    assert err["reason"] == "WOULD_SPLIT"
    assert r.err.count("split") == 1, r.err
    assert "hint: skeletonlab apply DOC remove --nodes ID --policy transfer --to NEIGHBOUR" in r.err


def test_copy_paste(cli, small_doc):
    before, _ = nodes_of(cli, small_doc)
    rev = cli.ok("info", small_doc)["revision"]
    j = cli.ok("apply", small_doc, "copy", "--nodes", "4,5,6", "--source", "4")
    # Copy changes no node, and an empty result is not a revision.
    assert (j["added"], j["removed"], j["changed"], j["added_links"]) == ([], [], [], [])
    assert j["committed"] is False and j["revision"] == rev
    r = cli.run("apply", small_doc, "copy", "--nodes", "4,5,6", "--source", "4", json_out=False)
    assert r.rc == 0 and "nothing changed (revision %d)" % rev in r.out, repr(r)
    j = cli.ok("apply", small_doc, "paste", "--destination", "0")
    assert len(j["added"]) == 2  # the copies of 5 and 6; 4 merges into 0
    nodes, links = nodes_of(cli, small_doc)
    assert len(nodes) == len(before) + 2
    new = sorted(j["added"])
    # 5 sits 1 to the right of 4 and lands 1 to the right of 0.
    assert any(close(pos(nodes[i]), (1, 0, 0)) for i in new)
    assert all((0, i) in links for i in new)
    # The clipboard is per user: bob has none.
    err, r = cli.refused("apply", small_doc, "paste", "--destination", "0", user="bob",
                         code="FAILED_PRECONDITION")


def test_merge(cli, small_doc):
    j = cli.ok("apply", small_doc, "merge", "--nodes", "0,5", "--position", "keep-a")
    assert j["removed"] == [5]
    info = cli.ok("info", small_doc)
    assert info["loops"] == 1 and info["nodes"] == 6
    nodes, links = nodes_of(cli, small_doc)
    assert close(pos(nodes[0]), (0, 0, 0))
    assert (0, 4) in links


def test_link_unlink(cli, small_doc):
    j = cli.ok("apply", small_doc, "link", "--nodes", "0,5")
    assert j["added_links"] == [[0, 5]] and j["changed"] == [] or j["added_links"] == [[0, 5]]
    assert cli.ok("info", small_doc)["loops"] == 1
    j = cli.ok("apply", small_doc, "unlink", "--nodes", "1,2")  # the loop makes it safe
    assert j["removed_links"] == [[1, 2]]
    err, r = cli.refused("apply", small_doc, "unlink", "--nodes", "4,6", code="FAILED_PRECONDITION")
    assert err["reason"] == "WOULD_SPLIT"
    err, r = cli.refused("apply", small_doc, "link", "--nodes", "4,5", code="FAILED_PRECONDITION")
    cli.usage("apply", small_doc, "link", "--nodes", "4")


def test_articulation(cli, small_doc):
    j = cli.ok("apply", small_doc, "articulation", "--nodes", "2")
    assert j["changed"] == [2]
    assert cli.ok("info", small_doc)["kinds"]["articulation"] == 1
    nodes, _ = nodes_of(cli, small_doc)
    assert nodes[2]["articulation"] is True
    err, r = cli.refused("apply", small_doc, "articulation", "--nodes", "1,2",
                         code="FAILED_PRECONDITION")
    assert err["reason"] == "NOT_A_JOINT" and err["nodes"] == [1]
    assert "node: 1" in r.err
    j = cli.ok("apply", small_doc, "articulation", "--nodes", "2", "--off")
    assert cli.ok("info", small_doc)["kinds"]["articulation"] == 0


def test_unknown_node_is_named(cli, small_doc):
    err, r = cli.refused("apply", small_doc, "move", "--nodes", "3,99", "--translation", "1,0,0",
                         code="NOT_FOUND")
    assert err["nodes"] == [99]
    assert "99" in r.err and "hint:" in r.err
    assert cli.ok("info", small_doc)["revision"] == 0  # nothing applied


# ---------------------------------------------------------------- branch mode

def test_prune(cli, small_doc):
    # 2-4 is internal (both ends branching): nothing to prune.
    cli.refused("apply", small_doc, "prune", "--branch", "2-4", code="FAILED_PRECONDITION")
    j = cli.ok("apply", small_doc, "prune", "--branch", "4-5")
    assert j["removed"] == [5]
    assert j["report"]["values"]["removed_nodes"] == 1


def test_remove_branch_internal(cli, small_doc):
    j = cli.ok("apply", small_doc, "remove-branch", "--branch", "2-4")
    # Interior node 2 removed and the ends 1 and 4 merged at their midpoint.
    assert 2 in j["removed"]
    info = cli.ok("info", small_doc)
    assert info["nodes"] == 5 and info["kinds"]["branching"] == 1
    nodes, _ = nodes_of(cli, small_doc)
    merged = [n for i, n in nodes.items() if i in (1, 4)]
    assert len(merged) == 1 and close(pos(merged[0]), (2, 0, 0))


def test_remove_spurious(cli):
    # A branching node 1 with a short leaf 3 whose ball contains its end.
    skel = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
5
0 0 0 0 0.3 1 1
1 1 0 0 0.3 3 0 2 3
2 2 0 0 0.3 2 1 4
3 1 0.2 0 0.1 1 1
4 3 0 0 0.3 1 2
"""
    doc = cli.ok("import", cli.write("spur.skel", skel))["document"]
    j = cli.ok("apply", doc, "remove-spurious")
    assert j["report"]["op"] == "remove-spurious"
    assert 3 in j["removed"]
    assert [1, 3] in j["report"]["branches"]
    assert cli.ok("check", doc)["spurious_candidates"] == 0


def test_resample(cli, small_doc):
    j = cli.ok("apply", small_doc, "resample", "--branch", "1-2", "--count", "5")
    # The internal branch 1-2-4 (3 nodes) gets 5.
    info = cli.ok("info", small_doc)
    assert info["nodes"] == 9
    assert len(j["added"]) - len(j["removed"]) == 2
    cli.usage("apply", small_doc, "resample", "--count", "5")  # no branch, no --all
    cli.usage("apply", small_doc, "resample", "--all", "--count", "5", "--spacing", "1")
    cli.refused("apply", small_doc, "resample", "--branch", "0-1", "--count", "1",
                code="INVALID_ARGUMENT")


def zigzag_chain(cli, name="zigzag"):
    lines = []
    n = 9
    for i in range(n):
        nb = [j for j in (i - 1, i + 1) if 0 <= j < n]
        y = 0.3 if i % 2 else 0.0
        lines.append("%d %d %g 0 0.1 %d %s" % (i, i, y, len(nb), " ".join(map(str, nb))))
    text = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n%d\n%s\n" % (n, "\n".join(lines))
    return cli.ok("import", cli.write(name + ".skel", text))["document"]


def test_approximate(cli):
    doc = zigzag_chain(cli, "approx")
    j = cli.ok("apply", doc, "approximate", "--all", "--method", "douglas-peucker", "--tolerance",
               "1.0")
    # Every interior node is within 0.3 of the chord: only the ends stay.
    assert sorted(j["removed"]) == list(range(1, 8))
    assert cli.ok("info", doc)["nodes"] == 2


def test_smooth(cli):
    doc = zigzag_chain(cli, "smooth")
    j = cli.ok("apply", doc, "smooth", "--all", "--iterations", "2", "--strength", "0.5")
    assert j["changed"] and 0 not in j["changed"] and 8 not in j["changed"]  # ends fixed
    nodes, _ = nodes_of(cli, doc)
    assert max(abs(n["y"] - 0.15) for i, n in nodes.items() if 0 < i < 8) < 0.15


def test_cleanup_clusters(cli, small_doc):
    j = cli.ok("apply", small_doc, "cleanup-clusters", "--scale", "0.85")
    assert_apply_keys(j)
    assert j["report"]["op"] == "cleanup-clusters"


# ---------------------------------------------------------------- skeleton-wide

def test_transform_all(cli, small_doc):
    j = cli.ok("apply", small_doc, "transform-all", "--translation", "1,0,0", "--scale", "2",
               "--pivot", "0,0,0")
    assert sorted(j["changed"]) == list(range(7))
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (9, 0, 0))
    cli.usage("apply", small_doc, "transform-all")


def test_pose(cli, small_doc):
    # 5 is a leaf; its pivot is the branching end 4.
    j = cli.ok("apply", small_doc, "pose", "--node", "5", "--axis", "0,0,1", "--angle",
               str(math.pi / 2))
    assert j["changed"] == [5]
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (3, 1, 0), 1e-9)
    cli.usage("apply", small_doc, "pose", "--node", "5")  # no rotation


@pytest.mark.parametrize("op", ["fix-external", "recenter", "estimate-radii", "align-to-mesh"])
def test_mesh_operations_need_a_mesh(cli, small_doc, op):
    err, r = cli.refused("apply", small_doc, op, code="FAILED_PRECONDITION")
    assert err["reason"] == "NO_MESH", r
    assert "mesh attach" in r.err  # says what to do


def test_every_operation_has_help(cli):
    r = cli.run("apply", "--help", json_out=False, server=False)
    names = [l.split()[0] for l in r.out.splitlines() if l.startswith("  ")]
    assert len(names) == 31  # 26, and set-type, tag, untag, lock, unlock
    for name in ("set-type", "tag", "untag", "lock", "unlock"):
        assert name in names
    for name in names:
        h = cli.run("apply", "DOC", name, "--help", json_out=False, server=False)
        assert h.rc == 0 and ("apply DOC " + name) in h.out


# ---------------------------------------------------------------- batch options

def test_dry_run_commits_nothing(cli, small_doc):
    j = cli.ok("apply", small_doc, "remove", "--nodes", "5", "--dry-run")
    assert j["committed"] is False and j["removed"] == [5] and j["revision"] == 0
    assert j["would_be_revision"] == 1
    # A dry run that would change nothing names no revision.
    j = cli.ok("apply", small_doc, "copy", "--nodes", "5", "--source", "5", "--dry-run")
    assert j["committed"] is False and j["would_be_revision"] is None
    assert cli.ok("info", small_doc)["nodes"] == 7
    # The text says which revision the edit would make.
    r = cli.run("apply", small_doc, "remove", "--nodes", "5", "--dry-run", json_out=False)
    assert r.rc == 0 and "stays at revision 0; committing would make revision 1" in r.out, repr(r)


def test_expect_revision(cli, small_doc):
    err, r = cli.refused("apply", small_doc, "remove", "--nodes", "5", "--expect-revision", "3",
                         code="ABORTED")
    assert "--expect-revision" in r.err
    j = cli.ok("apply", small_doc, "remove", "--nodes", "5", "--expect-revision", "0")
    assert j["revision"] == 1


def test_request_id_is_applied_once(cli, small_doc):
    a = cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "1,0,0",
               "--request-id", "req-1")
    b = cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "1,0,0",
               "--request-id", "req-1")
    assert a["revision"] == b["revision"] == 1
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (5, 0, 0))


def test_apply_usage_errors(cli, small_doc):
    cli.usage("apply", small_doc)
    cli.usage("apply", small_doc, "nosuchop")
    cli.usage("apply", small_doc, "move", "--nodes", "1")  # no translation
    cli.usage("apply", small_doc, "move", "--nodes", "1", "--translation", "1,2")
    cli.usage("apply", small_doc, "move", "--nodes", "1", "--translation", "1,2,nan")
    cli.usage("apply", small_doc, "move", "--nodes", "1", "--translation", "1,0,0", "--bogus")
    cli.usage("apply", small_doc, "prune", "--branch", "3")
    cli.usage("apply", small_doc, "transform", "--nodes", "1", "--axis", "0,0,1")  # no angle
    assert cli.ok("info", small_doc)["revision"] == 0


# ---------------------------------------------------------------- history

def test_undo_redo(cli, small_doc):
    cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,1,0")
    j = cli.ok("undo", small_doc)
    assert j["revision"] == 2 and j["step_revision"] == 1 and j["changed"] == [5]
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (4, 0, 0))
    j = cli.ok("redo", small_doc)
    assert j["revision"] == 3
    nodes, _ = nodes_of(cli, small_doc)
    assert close(pos(nodes[5]), (4, 1, 0))
    err, r = cli.refused("redo", small_doc, code="FAILED_PRECONDITION")
    assert err["reason"] == "NOTHING_TO_REDO"
    # Undo is per user.
    err, r = cli.refused("undo", small_doc, user="bob", code="FAILED_PRECONDITION")
    assert err["reason"] == "NOTHING_TO_UNDO"


def test_undo_conflict_names_who_changed_what(cli, small_doc):
    cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,1,0", user="alice")
    cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,1,0", user="bob")
    err, r = cli.refused("undo", small_doc, user="alice", code="FAILED_PRECONDITION")
    assert err["reason"] == "UNDO_CONFLICT"
    assert err["nodes"] == [5]
    assert err["conflicts"] == [{"node": 5, "user": "bob", "revision": 2}]
    assert "changed by bob at revision 2" in r.err
    assert cli.ok("undo", small_doc, user="bob")["revision"] == 3
    assert cli.ok("undo", small_doc, user="alice")["revision"] == 4


def test_log(cli, small_doc):
    cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,1,0", user="alice")
    cli.ok("apply", small_doc, "remove", "--nodes", "6", user="bob")
    cli.ok("undo", small_doc, user="bob")
    j = cli.ok("log", small_doc)
    revs = j["revisions"]
    for r in revs:
        assert {"revision", "author", "time", "op", "kind"} <= set(r)
    assert [r["revision"] for r in revs] == [3, 2, 1, 0]
    assert (revs[0]["author"], revs[0]["kind"], revs[0]["of_revision"]) == ("bob", "undo", 2)
    assert revs[1]["of_revision"] is None
    assert (revs[1]["author"], revs[1]["op"], revs[1]["kind"]) == ("bob", "remove", "edit")
    assert (revs[2]["author"], revs[2]["op"]) == ("alice", "move")
    assert revs[3]["kind"] == "import"
    assert revs[0]["time"].endswith("Z")
    assert [r["revision"] for r in cli.ok("log", small_doc, "--limit", "2")["revisions"]] == [3, 2]
    r = cli.run("log", small_doc, json_out=False)
    assert r.rc == 0 and "alice" in r.out and "REVISION" in r.out
    assert "undo of revision 2 (remove)" in r.out, r.out


def test_restore(cli, small_doc):
    cli.ok("apply", small_doc, "remove", "--nodes", "5,6")
    assert cli.ok("info", small_doc)["nodes"] == 5
    j = cli.ok("restore", small_doc, "0")
    assert j["revision"] == 2 and sorted(j["added"]) == [5, 6]
    info = cli.ok("info", small_doc)
    assert (info["nodes"], info["links"], info["revision"]) == (7, 6, 2)
    top = cli.ok("log", small_doc)["revisions"][0]
    assert (top["kind"], top["of_revision"]) == ("restore", 0)
    r = cli.run("log", small_doc, json_out=False)
    assert "restore of revision 0 (import)" in r.out, r.out
    # Restoring what the document already holds commits nothing.
    j = cli.ok("restore", small_doc, "2")
    assert j["revision"] == 2 and j["added"] == [] and j["removed"] == []
    assert cli.ok("info", small_doc)["revision"] == 2
    r = cli.run("restore", small_doc, "0", json_out=False)
    assert r.rc == 0 and "nothing changed: revision 2 already holds revision 0" in r.out, repr(r)
    err, r = cli.refused("restore", small_doc, "99", code="NOT_FOUND")
    cli.usage("restore", small_doc, "last")


# ---------------------------------------------------------------- collaboration

def test_select(cli, small_doc):
    j = cli.ok("select", small_doc, "--nodes", "1,2")
    assert {"document", "user", "nodes", "branches"} <= set(j)
    assert sorted(j["nodes"]) == [1, 2] and j["user"] == "local"
    assert sorted(cli.ok("select", small_doc, "--add", "--nodes", "3")["nodes"]) == [1, 2, 3]
    assert sorted(cli.ok("select", small_doc, "--undo")["nodes"]) == [1, 2]
    assert sorted(cli.ok("select", small_doc, "--redo")["nodes"]) == [1, 2, 3]
    assert sorted(cli.ok("select", small_doc)["nodes"]) == [1, 2, 3]
    assert sorted(cli.ok("select", small_doc, "--kind", "leaf")["nodes"]) == [0, 3, 5, 6]
    j = cli.ok("select", small_doc, "--branch", "4-5")
    assert j["branches"] == [[4, 5]]
    j = cli.ok("select", small_doc, "--branch", "2-4", "--branch-nodes")
    assert sorted(j["nodes"]) == [1, 2, 4]
    assert cli.ok("select", small_doc, "--none")["nodes"] == []
    # Selections are per user.
    assert cli.ok("select", small_doc, user="bob")["nodes"] == []
    err, r = cli.refused("select", small_doc, "--nodes", "42", code="NOT_FOUND")
    assert 42 in err["nodes"]
    cli.usage("select", small_doc, "--nodes", "1", "--all")
    cli.usage("select", small_doc, "--add")
    cli.usage("select", small_doc, "--kind", "tree")


def test_comments(cli, small_doc):
    c1 = cli.ok("comment", small_doc, "--node", "2", "--text", "is this joint needed?")
    for key in ("id", "author", "text", "resolved", "node", "branch"):
        assert key in c1
    assert (c1["node"], c1["text"], c1["resolved"], c1["author"]) == (
        2, "is this joint needed?", False, "local")
    assert c1["branch"] is None
    assert close(c1["position"], (2, 0, 0))
    c2 = cli.ok("comment", small_doc, "--branch", "4-5", "--text", "too short", user="bob")
    assert c2["branch"] == [4, 5] and c2["node"] is None and c2["author"] == "bob"
    c3 = cli.ok("comment", small_doc, "--text", "looks good overall")
    assert c3["node"] is None and c3["branch"] is None
    listed = cli.ok("comments", small_doc)["comments"]
    assert sorted(c["id"] for c in listed) == sorted([c1["id"], c2["id"], c3["id"]])
    assert cli.ok("comment", small_doc, "--resolve", c1["id"])["resolved"] is True
    open_ids = [c["id"] for c in cli.ok("comments", small_doc)["comments"]]
    assert c1["id"] not in open_ids
    all_ids = [c["id"] for c in cli.ok("comments", small_doc, "--all")["comments"]]
    assert c1["id"] in all_ids
    assert cli.ok("comment", small_doc, "--reopen", c1["id"])["resolved"] is False
    assert cli.ok("comment", small_doc, "--edit", c3["id"], "--text", "ok")["text"] == "ok"
    # Another user's comment cannot be edited.
    cli.refused("comment", small_doc, "--edit", c2["id"], "--text", "mine now",
                code="PERMISSION_DENIED")
    assert cli.ok("comment", small_doc, "--delete", c3["id"]) == {"deleted": c3["id"]}
    # A comment whose node goes keeps its last position.
    cli.ok("apply", small_doc, "remove", "--nodes", "2")
    kept = [c for c in cli.ok("comments", small_doc, "--all")["comments"] if c["id"] == c1["id"]]
    assert close(kept[0]["position"], (2, 0, 0))
    cli.refused("comment", small_doc, "--node", "77", "--text", "x", code="NOT_FOUND")
    cli.refused("comment", small_doc, "--text", "", code="INVALID_ARGUMENT")
    cli.usage("comment", small_doc, "--node", "1")  # no text
    cli.usage("comment", small_doc, "--node", "1", "--branch", "1-2", "--text", "x")
    r = cli.run("comments", small_doc, json_out=False)
    assert r.rc == 0 and "too short" in r.out


def test_share(cli, small_doc):
    cli.usage("share", small_doc, "bob", "admin")
    cli.usage("share", small_doc, "bob")
    # Without an auth file roles restrict nothing, but they are kept.
    j = cli.ok("share", small_doc, "bob", "editor")
    assert (j["document"], j["user"], j["role"]) == (small_doc, "bob", "editor")
    assert j["shares"] == [{"user": "bob", "role": "editor"}]
    assert cli.ok("info", small_doc)["shares"] == [{"user": "bob", "role": "editor"}]
    j = cli.ok("share", small_doc, "bob", "none")
    assert j["role"] is None and j["shares"] == []
    err, r = cli.refused("share", small_doc, "local", "viewer", code="INVALID_ARGUMENT")
    assert err["reason"] == "BAD_ROLE"  # the owner's role cannot change
    r = cli.run("share", small_doc, "carol", "viewer", json_out=False)
    assert r.rc == 0 and "carol" in r.out and "viewer" in r.out


# ---------------------------------------------------------------- run

def test_run_recipe_is_one_batch(cli, small_doc):
    recipe = cli.write("recipe.json", json.dumps([
        {"op": "move", "nodes": [5], "translation": [0, 0, 1]},
        {"op": "set-radius", "nodes": [0, 3], "mode": "set", "value": 0.5},
        {"op": "articulation", "nodes": [2]},
        {"op": "prune", "branch": [4, 6]},
    ]))
    j = cli.ok("run", small_doc, recipe)
    assert j["revision"] == 1 and j["committed"] is True
    assert [r["op"] for r in j["reports"]] == ["move", "set-radius", "articulation", "prune"]
    assert j["removed"] == [6]
    assert sorted(j["changed"]) == [0, 2, 3, 5]
    log = cli.ok("log", small_doc)["revisions"]
    assert log[0]["revision"] == 1 and log[0]["op"] == "move+set-radius+articulation+prune"
    # One undo step for the whole recipe.
    assert cli.ok("undo", small_doc)["revision"] == 2
    info = cli.ok("info", small_doc)
    assert (info["nodes"], info["kinds"]["articulation"]) == (7, 0)


def test_run_recipe_from_stdin_with_underscored_keys(cli, small_doc):
    recipe = json.dumps([{"op": "move", "nodes": [5], "translation": [1, 0, 0],
                          "keep_inside": False},
                         {"op": "remove-branch", "branch": "2-4", "policy": "keep-start"}])
    j = cli.ok("run", small_doc, "-", stdin=recipe)
    assert len(j["reports"]) == 2


def test_run_refused_commits_nothing(cli, small_doc):
    recipe = cli.write("refused.json", json.dumps([
        {"op": "move", "nodes": [5], "translation": [0, 0, 1]},
        {"op": "remove", "nodes": [99]},
    ]))
    err, r = cli.refused("run", small_doc, recipe, code="NOT_FOUND")
    assert err["nodes"] == [99]
    assert cli.ok("info", small_doc)["revision"] == 0


def test_run_dry_run(cli, small_doc):
    recipe = cli.write("dry.json", json.dumps([{"op": "remove", "nodes": [5]}]))
    j = cli.ok("run", small_doc, recipe, "--dry-run")
    assert j["committed"] is False and j["removed"] == [5]
    assert cli.ok("info", small_doc)["nodes"] == 7


@pytest.mark.parametrize("text,needle", [
    ("not json", "not valid JSON"),
    ('{"op": "move"}', "list of operations"),
    ("[]", "no operations"),
    ('[{"nodes": [1]}]', "\"op\""),
    ('[{"op": "fly"}]', "unknown operation"),
    ('[{"op": "move", "nodes": [1], "translation": [1, 0, 0], "speed": 3}]', "unknown key"),
    ('[{"op": "move", "nodes": [1], "translation": [1, 0]}]', "operation 1"),
    ('[{"op": "prune", "branch": [4, 5]}, {"op": "prune"}]', "operation 2"),
])
def test_run_malformed_recipes_are_usage_errors(cli, small_doc, text, needle):
    path = cli.write("bad-recipe.json", text)
    r = cli.usage("run", small_doc, path)
    assert needle in r.err, r
    assert cli.ok("info", small_doc)["revision"] == 0


def test_run_missing_recipe(cli, small_doc):
    cli.usage("run", small_doc, os.path.join(cli.tmp, "missing.json"))


# ---------------------------------------------------------------- watch

def watch_proc(cli, *args):
    return subprocess.Popen([CLI, "--server", cli.address, "--json", "watch"] + list(args),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_watch_snapshot_then_changes(cli, small_doc):
    p = watch_proc(cli, small_doc, "--count", "3", "--only", "snapshot,change")
    first = json.loads(p.stdout.readline())
    assert first["event"] == "snapshot" and first["reason"] == "INITIAL"
    assert (first["revision"], first["nodes"], first["links"]) == (0, 7, 6)
    cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,0,1", user="alice")
    cli.ok("apply", small_doc, "remove", "--nodes", "6")
    out, err = p.communicate(timeout=30)
    assert p.returncode == 0, err
    lines = [json.loads(l) for l in out.splitlines()]
    assert len(lines) == 2
    a, b = lines
    assert (a["event"], a["revision"], a["author"], a["op"], a["changed"]) == (
        "change", 1, "alice", "move", [5])
    assert (b["revision"], b["removed"], b["removed_links"]) == (2, [6], [[4, 6]])


def test_watch_from_revision_resumes_with_changes(cli, small_doc):
    for i in range(3):
        cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,0,1")
    r = cli.run("watch", small_doc, "--from", "1", "--count", "2", "--only", "snapshot,change",
                timeout=30)
    assert r.rc == 0, repr(r)
    lines = [json.loads(l) for l in r.out.splitlines()]
    assert [(l["event"], l["revision"]) for l in lines] == [("change", 2), ("change", 3)]


def test_watch_presence_and_comments(cli, small_doc):
    p = watch_proc(cli, small_doc, "--only", "comment", "--count", "1")
    time.sleep(0.5)
    cli.ok("comment", small_doc, "--node", "1", "--text", "watch me", user="carol")
    out, err = p.communicate(timeout=30)
    assert p.returncode == 0, err
    e = json.loads(out.splitlines()[0])
    assert (e["event"], e["kind"], e["user"], e["comment"]["text"]) == (
        "comment", "ADDED", "carol", "watch me")
    r = cli.run("watch", small_doc, "--count", "1", "--only", "presence", user="dave", timeout=30)
    e = json.loads(r.out.splitlines()[0])
    assert "dave" in [p["user"] for p in e["presence"]]


def test_watch_ctrl_c_ends_with_status_0(cli, small_doc):
    p = watch_proc(cli, small_doc)
    json.loads(p.stdout.readline())  # the snapshot
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 0, err


def test_watch_human(cli, small_doc):
    r = cli.run("watch", small_doc, "--count", "1", json_out=False, timeout=30)
    assert r.rc == 0 and r.out.startswith("snapshot  revision 0: 7 nodes, 6 links")


def test_watch_unknown_document(cli):
    cli.refused("watch", "nosuchdoc", "--count", "1", code="NOT_FOUND")
