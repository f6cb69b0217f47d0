"""Node annotations through skeletonlab against a real server: set-type (by
name and by number), tag and untag, lock and unlock, the --protect-types of
the automatic operations with the `kept` nodes of their reports, select
--type and --tag, the type, tag and lock counts of `info`, the soma findings
of `check`, and the type, tags and lock of every node that `watch --skeleton`
prints.

The test document (conftest.SMALL_SKEL), all radii 0.2:

       3 (1,1,0)
       |
  0 -- 1 -- 2 -- 4 -- 5        x = 0, 1, 2, 3, 4 on the x axis
                 |
                 6 (3,-1,0)
"""
import json
import re

import pytest

from conftest import SMALL_SKEL, skeleton_of  # noqa: F401  (SMALL_SKEL: the layout above)


def nodes_of(cli, doc):
    """The document's nodes {id: node} from a watch snapshot."""
    return skeleton_of(cli, doc)[0]


def revision_of(cli, doc):
    return cli.ok("info", doc)["revision"]


# A chain 0-1-2-3-4 along x whose middle node 2 sits off the axis: smoothing
# moves 1, 2 and 3.
BENT_SKEL = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
5
0 0 0 0 0.1 1 1
1 1 0 0 0.1 2 0 2
2 2 1 0 0.1 2 1 3
3 3 0 0 0.1 2 2 4
4 4 0 0 0.1 1 3
"""

# Two components, 0-1-2 and 3-4.
TWO_PARTS_SKEL = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
5
0 0 0 0 0.3 1 1
1 1 0 0 0.2 2 0 2
2 2 0 0 0.1 1 1
3 0 5 0 0.2 1 4
4 1 5 0 0.2 1 3
"""


@pytest.fixture
def bent_doc(cli):
    return cli.ok("import", cli.write("bent.skel", BENT_SKEL), "--name", "bent")["document"]


@pytest.fixture
def two_parts_doc(cli):
    return cli.ok("import", cli.write("two.skel", TWO_PARTS_SKEL), "--name", "two")["document"]


# ---------------------------------------------------------------- types

def test_set_type_by_name_and_number_then_info_counts_types(cli, small_doc):
    info = cli.ok("info", small_doc)
    assert info["types"] == {"0": 7}
    assert info["tags"] == {} and info["locked"] == 0
    j = cli.ok("apply", small_doc, "set-type", "--nodes", "1", "--type", "soma")
    assert j["committed"] is True and j["changed"] == [1] and j["report"]["op"] == "set-type"
    j = cli.ok("apply", small_doc, "set-type", "--nodes", "0,2", "--type", "3")
    assert sorted(j["changed"]) == [0, 2]
    cli.ok("apply", small_doc, "set-type", "--nodes", "5", "--type", "Basal-Dendrite")
    cli.ok("apply", small_doc, "set-type", "--nodes", "6", "--type", "apical_dendrite")
    cli.ok("apply", small_doc, "set-type", "--nodes", "3", "--type", "12")  # custom
    info = cli.ok("info", small_doc)
    assert info["revision"] == 5
    assert info["types"] == {"0": 1, "1": 1, "3": 3, "4": 1, "12": 1}
    assert list(info["types"]) == ["0", "1", "3", "4", "12"]  # numeric order
    nodes = nodes_of(cli, small_doc)
    assert [nodes[i]["type"] for i in range(7)] == [3, 1, 3, 12, 0, 3, 4]
    r = cli.run("info", small_doc, json_out=False)
    assert r.rc == 0, repr(r)
    assert re.search(r"types\s+0 undefined: 1, 1 soma: 1, 3 basal-dendrite: 3, "
                     r"4 apical-dendrite: 1, 12: 1", r.out), r.out
    assert re.search(r"locked\s+0", r.out), r.out


def test_set_type_usage(cli, small_doc):
    r = cli.usage("apply", small_doc, "set-type", "--nodes", "1", "--type", "tentacle")
    for name in ("soma", "axon", "basal-dendrite", "end-point"):
        assert name in r.err, r.err
    cli.usage("apply", small_doc, "set-type", "--nodes", "1", "--type", "4294967296")
    cli.usage("apply", small_doc, "set-type", "--type", "soma")  # no nodes
    h = cli.run("apply", "DOC", "set-type", "--help", json_out=False, server=False)
    assert h.rc == 0 and "--type TYPE" in h.out
    for name in ("0 undefined", "1 soma", "2 axon", "3 basal-dendrite", "6 end-point"):
        assert name in h.out, h.out
    assert revision_of(cli, small_doc) == 0


def test_undo_of_set_type_restores_the_type(cli, small_doc):
    cli.ok("apply", small_doc, "set-type", "--nodes", "4,5", "--type", "axon")
    assert nodes_of(cli, small_doc)[4]["type"] == 2
    j = cli.ok("undo", small_doc)
    assert j["revision"] == 2 and sorted(j["changed"]) == [4, 5]
    nodes = nodes_of(cli, small_doc)
    assert nodes[4]["type"] == 0 and nodes[5]["type"] == 0
    assert cli.ok("info", small_doc)["types"] == {"0": 7}
    cli.ok("redo", small_doc)
    assert cli.ok("info", small_doc)["types"] == {"0": 5, "2": 2}


def test_select_by_type(cli, small_doc):
    cli.ok("apply", small_doc, "set-type", "--nodes", "1", "--type", "soma")
    cli.ok("apply", small_doc, "set-type", "--nodes", "4,5,6", "--type", "2")
    assert cli.ok("select", small_doc, "--type", "soma")["nodes"] == [1]
    assert sorted(cli.ok("select", small_doc, "--type", "axon")["nodes"]) == [4, 5, 6]
    assert sorted(cli.ok("select", small_doc, "--type", "2")["nodes"]) == [4, 5, 6]
    j = cli.ok("select", small_doc, "--add", "--type", "1")
    assert sorted(j["nodes"]) == [1, 4, 5, 6]
    assert cli.ok("select", small_doc, "--type", "end-point")["nodes"] == []
    cli.usage("select", small_doc, "--type", "tentacle")
    cli.usage("select", small_doc, "--type", "soma", "--tag", "x")  # one target
    cli.usage("select", small_doc, "--type", "soma", "--all")


# ---------------------------------------------------------------- tags

def test_tag_untag_and_select_by_tag(cli, small_doc):
    j = cli.ok("apply", small_doc, "tag", "--nodes", "3,5", "--tag", "ends")
    assert sorted(j["changed"]) == [3, 5] and j["report"]["op"] == "tag"
    cli.ok("apply", small_doc, "tag", "--nodes", "5", "--tag", "check me")
    info = cli.ok("info", small_doc)
    assert info["tags"] == {"check me": 1, "ends": 2}
    nodes = nodes_of(cli, small_doc)
    assert nodes[5]["tags"] == ["check me", "ends"]  # sorted
    assert nodes[3]["tags"] == ["ends"] and nodes[0]["tags"] == []
    assert sorted(cli.ok("select", small_doc, "--tag", "ends")["nodes"]) == [3, 5]
    j = cli.ok("apply", small_doc, "untag", "--nodes", "3", "--tag", "ends")
    assert j["changed"] == [3]
    assert cli.ok("select", small_doc, "--tag", "ends")["nodes"] == [5]
    assert cli.ok("info", small_doc)["tags"] == {"check me": 1, "ends": 1}
    assert nodes_of(cli, small_doc)[3]["tags"] == []
    r = cli.run("info", small_doc, json_out=False)
    assert re.search(r"tags\s+check me: 1, ends: 1", r.out), r.out
    assert cli.ok("select", small_doc, "--tag", "nobody-has-this")["nodes"] == []
    cli.usage("apply", small_doc, "tag", "--nodes", "1")  # no --tag
    cli.usage("select", small_doc, "--tag", "")


# ---------------------------------------------------------------- locks

def test_a_locked_node_refuses_a_move_until_unlocked(cli, small_doc):
    j = cli.ok("apply", small_doc, "lock", "--nodes", "5")
    assert j["revision"] == 1 and j["changed"] == [5]
    assert cli.ok("info", small_doc)["locked"] == 1
    assert nodes_of(cli, small_doc)[5]["locked"] is True
    err, r = cli.refused("apply", small_doc, "move", "--nodes", "5", "--translation", "0,0,1",
                         code="FAILED_PRECONDITION")
    assert err["reason"] == "NODE_LOCKED"
    assert 5 in err["nodes"]
    assert "unlock" in r.err  # says what to do
    # Nothing changed.
    assert revision_of(cli, small_doc) == 1
    node = nodes_of(cli, small_doc)[5]
    assert (node["x"], node["y"], node["z"]) == (4, 0, 0)
    # Annotations are allowed on a locked node.
    cli.ok("apply", small_doc, "set-type", "--nodes", "5", "--type", "end-point")
    cli.ok("apply", small_doc, "tag", "--nodes", "5", "--tag", "tip")
    j = cli.ok("apply", small_doc, "unlock", "--nodes", "5")
    assert j["changed"] == [5]
    assert cli.ok("info", small_doc)["locked"] == 0
    j = cli.ok("apply", small_doc, "move", "--nodes", "5", "--translation", "0,0,1")
    assert j["committed"] is True and j["changed"] == [5]
    node = nodes_of(cli, small_doc)[5]
    assert (node["x"], node["y"], node["z"]) == (4, 0, 1)
    assert node["locked"] is False and node["type"] == 6 and node["tags"] == ["tip"]


def test_lock_refuses_remove_in_text_output(cli, small_doc):
    cli.ok("apply", small_doc, "lock", "--nodes", "2")
    r = cli.run("apply", small_doc, "remove", "--nodes", "2", json_out=False)
    assert r.rc == 1, repr(r)
    assert "FAILED_PRECONDITION" in r.err and "NODE_LOCKED" in r.err
    assert revision_of(cli, small_doc) == 1


# ---------------------------------------------------------------- protect-types

def test_protected_types_are_kept_by_automatic_operations(cli, bent_doc):
    cli.ok("apply", bent_doc, "set-type", "--nodes", "2", "--type", "soma")
    # By default somas are protected: 2 stays, and the report says so.
    j = cli.ok("apply", bent_doc, "smooth", "--all", "--iterations", "1", "--dry-run")
    assert 2 in j["report"]["kept"], j
    assert 2 not in j["changed"]
    assert j["committed"] is False
    r = cli.run("apply", bent_doc, "smooth", "--all", "--iterations", "1", "--dry-run",
                json_out=False)
    assert r.rc == 0 and "kept 1 node as it was (locked or of a protected type): 2" in r.out, repr(r)
    # none: only locked nodes are protected.
    j = cli.ok("apply", bent_doc, "smooth", "--all", "--iterations", "1", "--dry-run",
               "--protect-types", "none")
    assert 2 in j["changed"] and j["report"]["kept"] == []
    # Types by name and number.
    cli.ok("apply", bent_doc, "set-type", "--nodes", "1", "--type", "axon")
    j = cli.ok("apply", bent_doc, "smooth", "--all", "--iterations", "1", "--dry-run",
               "--protect-types", "soma,2")
    assert sorted(j["report"]["kept"]) == [1, 2], j
    j = cli.ok("apply", bent_doc, "smooth", "--all", "--iterations", "1", "--dry-run",
               "--protect-types", "axon")
    assert j["report"]["kept"] == [1] and 2 in j["changed"]
    # A locked node is kept whatever the types.
    cli.ok("apply", bent_doc, "lock", "--nodes", "3")
    j = cli.ok("apply", bent_doc, "smooth", "--all", "--iterations", "1",
               "--protect-types", "none")
    assert j["committed"] is True
    assert 3 in j["report"]["kept"] and 3 not in j["changed"]
    assert j["reports"][0]["kept"] == j["report"]["kept"]
    assert j["kept"] == j["report"]["kept"]  # every report's, once each


def test_protect_types_usage_and_recipes(cli, bent_doc):
    cli.usage("apply", bent_doc, "smooth", "--all", "--protect-types", "tentacle")
    cli.usage("apply", bent_doc, "smooth", "--all", "--protect-types", "1,,2")
    h = cli.run("apply", "DOC", "resample", "--help", json_out=False, server=False)
    assert h.rc == 0 and "--protect-types LIST" in h.out and "none" in h.out
    cli.ok("apply", bent_doc, "set-type", "--nodes", "2", "--type", "soma")
    recipe = cli.write("protect.json", json.dumps([
        {"op": "smooth", "all": True, "iterations": 1, "protect_types": ["soma", 4]},
        {"op": "smooth", "all": True, "iterations": 1, "protect-types": []},
    ]))
    j = cli.ok("run", bent_doc, recipe, "--dry-run")
    assert 2 in j["reports"][0]["kept"]
    assert j["reports"][1]["kept"] == []
    assert 2 in j["changed"]  # the second smoothing moved it
    assert revision_of(cli, bent_doc) == 1


# ---------------------------------------------------------------- check

def test_check_reports_somas_per_component(cli, two_parts_doc):
    j = cli.ok("check", two_parts_doc)
    assert j["typed"] is False and j["somas"] == []
    assert j["components_without_soma"] == [] and j["components_with_several_somas"] == []
    r = cli.run("check", two_parts_doc, json_out=False)
    assert r.rc == 0 and re.search(r"components without soma\s+- \(untyped\)", r.out), r.out
    cli.ok("apply", two_parts_doc, "set-type", "--nodes", "0,2", "--type", "soma")
    cli.ok("apply", two_parts_doc, "set-type", "--nodes", "1,3,4", "--type", "axon")
    j = cli.ok("check", two_parts_doc)
    assert j["typed"] is True
    assert sorted(j["somas"]) == [0, 2]  # two somas, not linked to each other
    assert j["components_without_soma"] == [3]
    assert j["components_with_several_somas"] == [0]
    r = cli.run("check", two_parts_doc, json_out=False)
    assert r.rc == 0
    assert re.search(r"components without soma\s+1 \(3\)", r.out), r.out
    assert re.search(r"components with several somas\s+1 \(0\)", r.out), r.out
    assert re.search(r"somas\s+2 \(", r.out), r.out
    # One soma of three linked type-1 nodes: one component with one soma.
    cli.ok("apply", two_parts_doc, "set-type", "--nodes", "1", "--type", "soma")
    j = cli.ok("check", two_parts_doc)
    assert j["somas"] == [0]  # named by its node of largest radius (0.3)
    assert j["components_with_several_somas"] == []
    assert j["components_without_soma"] == [3]


# ---------------------------------------------------------------- import

def test_swc_types_arrive_with_the_import(cli):
    swc = ("# a tiny neuron\n"
           "1 1 0 0 0 1.0 -1\n"
           "2 2 1 0 0 0.2 1\n"
           "3 2 2 0 0 0.2 2\n"
           "4 3 0 1 0 0.3 1\n")
    doc = cli.ok("import", cli.write("tiny.swc", swc))["document"]
    info = cli.ok("info", doc)
    assert info["types"] == {"1": 1, "2": 2, "3": 1}
    j = cli.ok("check", doc)
    assert j["typed"] is True and len(j["somas"]) == 1
    assert j["components_without_soma"] == []
