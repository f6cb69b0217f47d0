"""Reviewing as a team from the CLI against a real server: review marks per
user, staleness after edits by others, coverage computed by hand, the next
unreviewed branch, marks across a restart, branch names by their ends, and
comment threads with their resolver and orphaned anchors."""
import json
import subprocess
import time

import pytest

from conftest import CLI, Cli, ServerProcess, SMALL_SKEL, skeleton_of

# SMALL_SKEL (ids 0..6):
#
#        3
#        |
#   0 -- 1 -- 2 -- 4 -- 5
#                  |
#                  6
# Branches by name: 0-1, 1-2 (1, 2, 4), 1-3, 4-5, 4-6.


def doc_of(cli):
    return cli.ok("import", cli.write("review.skel", SMALL_SKEL))["document"]


def status(cli, doc, **kw):
    return cli.ok("review", "status", doc, **kw)


def test_three_reviewers_with_edits_in_between(cli):
    doc = doc_of(cli)
    rev = cli.ok("info", doc)["revision"]
    # alice names the internal branch 1-2-4 by its two ends.
    j = cli.ok("review", "mark", doc, "--branch", "1-4", user="alice")
    assert j["marked"] == [1, 2, 4]
    j = cli.ok("review", "mark", doc, "--nodes", "0,1,3", user="bob")
    assert j["marked"] == [0, 1, 3]
    # Marking is an annotation: no revision.
    assert cli.ok("info", doc)["revision"] == rev
    s = status(cli, doc)
    assert s["nodes"] == 7
    assert s["coverage"] == {"alice": pytest.approx(3 / 7), "bob": pytest.approx(3 / 7)}
    assert s["any"] == pytest.approx(5 / 7) and s["stale"] == []

    # carol moves node 2: alice's mark on it goes stale, by carol at rev + 1.
    cli.ok("apply", doc, "move", "--nodes", "2", "--translation", "0,1,0", user="carol")
    s = status(cli, doc)
    assert s["coverage"]["alice"] == pytest.approx(2 / 7)
    assert s["stale"] == [{"user": "alice", "nodes": [2], "changed_by": "carol",
                           "revision": rev + 1}]
    assert s["any"] == pytest.approx(4 / 7)
    # Locking changes no reviewed value: bob's mark on 0 stays fresh.
    cli.ok("apply", doc, "lock", "--nodes", "0", user="carol")
    assert status(cli, doc)["coverage"]["bob"] == pytest.approx(3 / 7)

    # carol removes leaf 5: node 4 loses a link, so alice's mark on 4 goes
    # stale at that revision; 6 nodes remain.
    cli.ok("apply", doc, "remove", "--nodes", "5", user="carol")
    s = status(cli, doc)
    assert s["nodes"] == 6
    assert s["coverage"] == {"alice": pytest.approx(1 / 6), "bob": pytest.approx(3 / 6)}
    assert s["any"] == pytest.approx(0.5)
    assert s["stale"] == [
        {"user": "alice", "nodes": [2], "changed_by": "carol", "revision": rev + 1},
        {"user": "alice", "nodes": [4], "changed_by": "carol", "revision": rev + 3}]

    # Next for alice (fresh: 1): branch 0-1 still has 0. For the team (fresh:
    # 0, 1, 3): branch 1-2 (now 1, 2, 4, 6: 5 is gone) has 2, 4, 6.
    assert cli.ok("review", "next", doc, user="alice") == {
        "document": doc, "team": False, "branch": "0-1", "nodes": [0], "remaining": 3}
    j = cli.ok("review", "next", doc, "--team", user="alice")
    assert (j["branch"], j["nodes"]) == ("1-2", [2, 4, 6])

    # alice reviews again: her marks are fresh; she clears one.
    cli.ok("review", "mark", doc, "--all", user="alice")
    s = status(cli, doc)
    assert s["coverage"]["alice"] == 1.0 and s["stale"] == []
    assert cli.ok("review", "next", doc, user="alice")["branch"] is None
    j = cli.ok("review", "clear", doc, "--nodes", "6", user="alice")
    assert j["cleared"] == [6] and j["coverage"]["alice"] == pytest.approx(5 / 6)
    # A mark already fresh at this revision is not "marked" again.
    assert cli.ok("review", "mark", doc, "--nodes", "0", user="alice")["marked"] == []
    cli.ok("review", "clear", doc, "--all", user="bob")
    assert "bob" not in status(cli, doc)["coverage"]

    # The text reads as English.
    r = cli.run("review", "status", doc, json_out=False)
    assert r.rc == 0, repr(r)
    assert "6 nodes at revision %d; reviewed by anyone: 5 nodes (83.3%%)" % (rev + 3) in r.out
    r = cli.run("review", "next", doc, user="alice", json_out=False)
    assert "branch 1-2: 1 node not reviewed by you (6); 1 left in all" in r.out, r.out


def test_review_refusals_change_nothing(cli):
    doc = doc_of(cli)
    cli.usage("review", "mark", doc)  # no target
    cli.usage("review", "mark", doc, "--all", "--nodes", "1")
    err, _ = cli.refused("review", "mark", doc, "--nodes", "1,99", code="NOT_FOUND")
    assert err["reason"] == "UNKNOWN_NODE" and err["nodes"] == [99]
    # 0 and 2 are neither linked nor the ends of one branch.
    err, _ = cli.refused("review", "mark", doc, "--branch", "0-2", code="NOT_FOUND")
    assert err["reason"] == "UNKNOWN_BRANCH"
    assert status(cli, doc)["coverage"] == {}
    cli.refused("review", "status", "nosuchdoc", code="NOT_FOUND")


def test_review_events_reach_watchers(cli):
    doc = doc_of(cli)
    w = subprocess.Popen([CLI, "--server", cli.address, "--json", "watch", doc, "--only",
                          "review", "--count", "2"], stdout=subprocess.PIPE, text=True)
    time.sleep(1.0)
    cli.ok("review", "mark", doc, "--nodes", "3", user="alice")
    cli.ok("review", "clear", doc, "--nodes", "3", user="alice")
    out, _ = w.communicate(timeout=30)
    events = [json.loads(line) for line in out.splitlines()]
    assert [(e["event"], e["kind"], e["user"], e["nodes"]) for e in events] == [
        ("review", "marked", "alice", [3]), ("review", "cleared", "alice", [3])]


def test_marks_and_staleness_survive_a_restart(tmp_path):
    server = ServerProcess().start()
    try:
        cli = Cli(server.address, str(tmp_path))
        doc = doc_of(cli)
        cli.ok("review", "mark", doc, "--all", user="alice")
        cli.ok("apply", doc, "move", "--nodes", "3", "--translation", "1,0,0", user="bob")
        before = status(cli, doc)
        assert before["stale"][0]["nodes"] == [3]
        server.stop()
        server.start()
        after = status(cli, doc)
        assert after == before
        # Staleness computed after the restart too.
        cli.ok("apply", doc, "move", "--nodes", "5", "--translation", "1,0,0", user="bob")
        assert [g["nodes"] for g in status(cli, doc)["stale"]] == [[3], [5]]
    finally:
        server.cleanup()


def test_branch_names_by_their_ends(cli):
    doc = doc_of(cli)
    # 1 and 4 are the ends of branch 1-2-4: select and comment by them.
    j = cli.ok("select", doc, "--branch", "1-4", "--branch-nodes")
    assert sorted(j["nodes"]) == [1, 2, 4]
    # Either order, and printed by the branch's one name (its first link).
    j = cli.ok("select", doc, "--branch", "4-1")
    assert j["branches"] == [[1, 2]]
    # Ends of no branch: refused, naming them.
    err, _ = cli.refused("select", doc, "--branch", "0-5", code="NOT_FOUND")
    assert err["reason"] == "UNKNOWN_BRANCH" and err["nodes"] == [0, 5]


def test_comment_threads_resolver_and_orphans(cli):
    doc = doc_of(cli)
    c = cli.ok("comment", doc, "--node", "5", "--text", "is 5 real?", user="alice")
    r = cli.ok("comment", doc, "--reply", c["id"], "--text", "looks spurious", user="bob")
    assert r["node"] == 5  # the thread's anchor
    cli.usage("comment", doc, "--reply", c["id"], "--node", "3", "--text", "x")
    err, _ = cli.refused("comment", doc, "--reply", "c999", "--text", "x", code="NOT_FOUND")
    j = cli.ok("comments", doc, "--all")
    thread = [x for x in j["comments"] if x["id"] == c["id"]][0]
    assert [x["text"] for x in thread["replies"]] == ["looks spurious"]
    assert all(x["id"] != r["id"] for x in j["comments"])  # replies live in their thread
    # bob resolves it: the comment says who and when.
    j = cli.ok("comment", doc, "--resolve", c["id"], user="bob")
    assert j["resolved_by"] == "bob" and j["resolved_at"]
    j = cli.ok("comment", doc, "--reopen", c["id"], user="alice")
    assert j["resolved_by"] is None and j["resolved_at"] is None
    # Removing node 5 orphans the thread; it keeps its last position.
    cli.ok("apply", doc, "remove", "--nodes", "5")
    j = cli.ok("comments", doc)
    thread = [x for x in j["comments"] if x["id"] == c["id"]][0]
    assert thread["orphaned"] is True and thread["position"] == [4, 0, 0]
    assert thread["replies"][0]["orphaned"] is True
    out = cli.run("comments", doc, json_out=False).out
    assert "node 5 (gone)" in out and "orphaned" in out, out
    # Undo brings the node back, and the thread is anchored again.
    cli.ok("undo", doc)
    thread = [x for x in cli.ok("comments", doc)["comments"] if x["id"] == c["id"]][0]
    assert thread["orphaned"] is False
    # A thread with replies is not deleted from under them.
    err, _ = cli.refused("comment", doc, "--delete", c["id"], user="alice",
                         code="FAILED_PRECONDITION")
    assert err["reason"] == "HAS_REPLIES"


def test_the_clipboard_survives_a_restart(tmp_path):
    server = ServerProcess().start()
    try:
        cli = Cli(server.address, str(tmp_path))
        doc = doc_of(cli)
        cli.ok("apply", doc, "copy", "--nodes", "4,5,6", "--source", "4")
        server.stop()
        server.start()
        j = cli.ok("apply", doc, "paste", "--destination", "0")
        assert len(j["added"]) == 2  # 5 and 6 again; 4 merges into 0
    finally:
        server.cleanup()


def branch_comment(cli, doc, cid):
    return [c for c in cli.ok("comments", doc, "--all")["comments"] if c["id"] == cid][0]


def test_branch_comments_follow_their_branch(cli):
    doc = doc_of(cli)
    # Anchored by the branch's two ends; stored by its one name.
    c = cli.ok("comment", doc, "--branch", "4-1", "--text", "too straight?")
    assert c["branch"] == [1, 2]
    # Resampling rebuilds the branch's links: the comment keeps naming it.
    cli.ok("apply", doc, "resample", "--branch", "1-2", "--count", "6")
    now = branch_comment(cli, doc, c["id"])
    _, links = skeleton_of(cli, doc)
    assert now["orphaned"] is False and now["branch"][0] == 1
    assert tuple(now["branch"]) in links
    # A midpoint on its first link: still the same branch, by its new name.
    a, b = now["branch"]
    cli.ok("apply", doc, "midpoint", "--nodes", "%d,%d" % (a, b))
    again = branch_comment(cli, doc, c["id"])
    assert again["orphaned"] is False and again["branch"][0] == 1
    assert again["branch"] != now["branch"]
    # Removing the whole branch (its ends merge) leaves nothing to follow:
    # orphaned, keeping its last name and position.
    cli.ok("apply", doc, "remove-branch", "--branch", "%d-%d" % tuple(again["branch"]))
    gone = branch_comment(cli, doc, c["id"])
    assert gone["orphaned"] is True
    assert (gone["branch"], gone["position"]) == (again["branch"], again["position"])
    out = cli.run("comments", doc, json_out=False).out
    assert "(gone)" in out, out
    # Undo brings the branch back, and the comment with it.
    cli.ok("undo", doc)
    back = branch_comment(cli, doc, c["id"])
    assert back["orphaned"] is False and back["branch"] == again["branch"]


def test_native_json_keeps_the_review_state(cli, tmp_path):
    doc = doc_of(cli)
    c1 = cli.ok("comment", doc, "--node", "5", "--text", "leaf 5?", user="alice")
    cli.ok("comment", doc, "--reply", c1["id"], "--text", "spurious", user="bob")
    c3 = cli.ok("comment", doc, "--branch", "1-4", "--text", "straight?", user="bob")
    cli.ok("comment", doc, "--resolve", c3["id"], user="carol")
    cli.ok("review", "mark", doc, "--all", user="alice")
    cli.ok("review", "mark", doc, "--nodes", "0,3", user="bob")
    cli.ok("apply", doc, "move", "--nodes", "3", "--translation", "0,1,0", user="carol")
    cli.ok("apply", doc, "remove", "--nodes", "5", user="carol")  # orphans c1's thread
    before_comments = cli.ok("comments", doc, "--all")["comments"]
    before = status(cli, doc)
    path = str(tmp_path / "review.json")
    assert cli.ok("export", doc, path)["lost"] == []
    j = cli.ok("import", path)
    copy = j["document"]
    assert j["report"]["repairs"] == [], j["report"]
    after_comments = cli.ok("comments", copy, "--all")["comments"]
    keys = ("id", "author", "text", "resolved", "resolved_by", "resolved_at", "node", "branch",
            "position", "orphaned", "created")
    strip = lambda cs: [{k: c[k] for k in keys} | {"replies": strip(c["replies"])}
                        if "replies" in c else {k: c[k] for k in keys} for c in cs]
    assert strip(after_comments) == strip(before_comments)
    assert after_comments[0]["orphaned"] is True and after_comments[0]["replies"]
    after = status(cli, copy)
    assert after["coverage"] == before["coverage"]
    assert [(g["user"], g["nodes"], g["changed_by"]) for g in after["stale"]] == \
        [(g["user"], g["nodes"], g["changed_by"]) for g in before["stale"]]
    # Other formats say what they cannot hold.
    lost = cli.ok("export", doc, str(tmp_path / "review.swc"))["lost"]
    assert "comments" in lost and "review marks" in lost
    # A file whose nodes are partly gone: the import says what it could not
    # anchor instead of dropping it silently.
    data = json.load(open(path))
    data["nodes"] = [n for n in data["nodes"] if n["id"] not in (0, 2)]
    data["links"] = [l for l in data["links"] if 0 not in l and 2 not in l]
    cut = str(tmp_path / "cut.json")
    json.dump(data, open(cut, "w"))
    report = cli.ok("import", cut)["report"]
    kinds = {r["kind"]: r["count"] for r in report["repairs"]}
    # Fresh marks on 0 (alice's, bob's) and on 2 (alice's); the branch
    # comment named 1-2 has neither its link nor its branch's ends.
    assert kinds.get("REVIEWS_DROPPED") == 3, report
    assert kinds.get("COMMENTS_ORPHANED") == 1, report


def test_restore_keeps_annotations_and_stales_marks(cli):
    doc = doc_of(cli)
    cli.ok("apply", doc, "move", "--nodes", "3", "--translation", "0,1,0")
    cli.ok("review", "mark", doc, "--all", user="alice")
    c = cli.ok("comment", doc, "--node", "3", "--text", "moved up", user="alice")
    r = cli.run("restore", doc, "0", json_out=False)
    assert r.rc == 0 and "comments and review marks stay as they are" in r.out, repr(r)
    # The restore moved node 3 back: alice's mark on it is stale, by the
    # restorer at revision 2; the comment is still there, on node 3.
    s = status(cli, doc)
    assert s["stale"] == [{"user": "alice", "nodes": [3], "changed_by": "local", "revision": 2}]
    assert [x["id"] for x in cli.ok("comments", doc)["comments"]] == [c["id"]]


def test_log_lists_annotations_beside_the_edits(cli):
    doc = doc_of(cli)
    r0 = cli.ok("info", doc)["revision"]
    c = cli.ok("comment", doc, "--node", "5", "--text", "is 5 real?\nsecond line", user="alice")
    cli.ok("review", "mark", doc, "--branch", "1-4", user="bob")
    cli.ok("apply", doc, "move", "--nodes", "2", "--translation", "0,1,0", user="carol")
    cli.ok("comment", doc, "--reply", c["id"], "--text", "looks spurious", user="bob")
    cli.ok("comment", doc, "--resolve", c["id"], user="carol")
    log = cli.ok("log", doc, "--limit", "0")["revisions"]
    top = [(e["revision"], e["kind"], e["op"], e["author"]) for e in log[:5]]
    # Newest first; an annotation follows (is listed before) the revision
    # that was current when it was made.
    assert top == [
        (r0 + 1, "comment", "resolve", "carol"),
        (r0 + 1, "comment", "reply", "bob"),
        (r0 + 1, "edit", "move", "carol"),
        (r0, "review", "review", "bob"),
        (r0, "comment", "comment", "alice")]
    assert log[4]["comment"] == c["id"]
    assert log[4]["summary"] == c["id"] + ' on node 5: "is 5 real?\u2026"'
    assert log[3]["nodes"] == 3 and log[3]["summary"] == "3 nodes of branch 1-4"
    # Staleness and anchors that follow edits are not listed on their own.
    assert [e["kind"] for e in log].count("review") == 1
    # --edits-only: the revisions as before.
    edits = cli.ok("log", doc, "--limit", "0", "--edits-only")["revisions"]
    assert [e["kind"] for e in edits] == [e["kind"] for e in log
                                          if e["kind"] not in ("comment", "review")]
    # Paging through the merged listing gives the same entries in order.
    paged = [(e["revision"], e["kind"], e["op"]) for e in
             cli.ok("log", doc, "--limit", "3")["revisions"]]
    assert paged == [(e["revision"], e["kind"], e["op"]) for e in log[:3]]
    text = cli.run("log", doc, json_out=False).out
    assert "resolve" in text and "review" in text and "3 nodes of branch 1-4" in text, text


def test_old_revisions_read_annotations_as_they_were(cli, tmp_path):
    doc = doc_of(cli)
    r0 = cli.ok("info", doc)["revision"]
    c = cli.ok("comment", doc, "--node", "5", "--text", "first", user="alice")
    cli.ok("review", "mark", doc, "--nodes", "2,3", user="bob")
    # r0 + 1: the move stales bob's mark on 2; the comment is edited,
    # resolved, and bob clears his mark on 3.
    cli.ok("apply", doc, "move", "--nodes", "2", "--translation", "0,1,0", user="carol")
    cli.ok("comment", doc, "--edit", c["id"], "--text", "second", user="alice")
    cli.ok("comment", doc, "--resolve", c["id"], user="carol")
    cli.ok("review", "clear", doc, "--nodes", "3", user="bob")
    # r0 + 2: node 5 goes, orphaning the comment.
    cli.ok("apply", doc, "remove", "--nodes", "5", user="carol")
    d = cli.ok("comment", doc, "--node", "3", "--text", "later", user="alice")

    then = cli.ok("comments", doc, "--all", "--revision", r0)["comments"]
    assert [(x["id"], x["text"], x["resolved"], x["orphaned"]) for x in then] == [
        (c["id"], "first", False, False)]
    mid = cli.ok("comments", doc, "--all", "--revision", r0 + 1)["comments"]
    assert [(x["text"], x["resolved_by"], x["orphaned"]) for x in mid] == [
        ("second", "carol", False)]
    now = cli.ok("comments", doc, "--all")["comments"]
    assert [(x["id"], x["orphaned"]) for x in now] == [(c["id"], True), (d["id"], False)]
    assert cli.ok("comments", doc, "--all", "--revision", r0 + 2)["comments"] == now

    s = cli.ok("review", "status", doc, "--revision", r0)
    assert (s["revision"], s["nodes"], s["coverage"], s["stale"]) == (
        r0, 7, {"bob": pytest.approx(2 / 7)}, [])
    s = cli.ok("review", "status", doc, "--revision", r0 + 1)
    assert s["coverage"] == {"bob": 0.0} and s["stale"] == [
        {"user": "bob", "nodes": [2], "changed_by": "carol", "revision": r0 + 1}]
    cli.refused("comments", doc, "--revision", r0 + 9, code="NOT_FOUND")
    cli.refused("review", "status", doc, "--revision", r0 + 9, code="NOT_FOUND")

    # An export of an old revision writes its annotations as they were.
    out = tmp_path / "old.json"
    cli.ok("export", doc, str(out), "--revision", r0)
    old = json.loads(out.read_text())
    assert [x["text"] for x in old["comments"]] == ["first"]
    assert sorted(m["node"] for m in old["reviews"]) == [2, 3]
