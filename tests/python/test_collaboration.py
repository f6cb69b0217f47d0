"""Several users on one document through the Python API: per-user undo and
its conflicts (with the exception's details), presence, comments, the feed."""

import time

import pytest

import skeletonlab
from conftest import expect_replica_matches_server, star_nodes


@pytest.fixture
def shared(connect_as):
    """The same star document opened by alice and by bob."""
    alice, bob = connect_as("alice"), connect_as("bob")
    nodes, links = star_nodes()
    doc_a = alice.create("shared star", nodes=nodes, links=links)
    doc_b = bob.open(doc_a.id)
    return doc_a, doc_b


def test_each_user_undoes_only_their_own_steps(shared):
    doc_a, doc_b = shared
    doc_a.move(nodes=[3], translation=(0, 0, 1))
    doc_b.move(nodes=[6], translation=(0, 0, 1))
    u = doc_a.undo()
    assert u.step_revision == 1
    doc_b.sync(u.revision)
    assert doc_b.nodes[3].position == (3.0, 0.0, 0.0)
    assert doc_b.nodes[6].position == (0.0, 3.0, 1.0)  # bob's edit stays
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        doc_a.undo()
    assert info.value.reason == "NOTHING_TO_UNDO"
    expect_replica_matches_server(doc_a)
    expect_replica_matches_server(doc_b)


def test_undo_conflict_names_who_changed_what(shared):
    doc_a, doc_b = shared
    doc_a.move(nodes=[3], translation=(0, 0, 1))
    r = doc_b.set_radius(nodes=[3], value=0.4)
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        doc_a.undo()
    e = info.value
    assert e.reason == "UNDO_CONFLICT"
    assert e.nodes == [3]
    assert e.conflicts == [skeletonlab.Conflict(node=3, user="bob", revision=r.revision)]
    assert "UNDO_CONFLICT" in str(e)
    # Nothing changed; once bob undoes his step, alice's undo is allowed again.
    assert doc_a.info().revision == r.revision
    doc_b.undo()
    doc_a.undo()
    doc_a.sync()
    assert doc_a.nodes[3] == skeletonlab.Node(3, (3.0, 0.0, 0.0), 0.1, False)


def test_redo_conflict(shared):
    doc_a, doc_b = shared
    doc_a.move(nodes=[3], translation=(0, 0, 1))
    doc_a.undo()
    r = doc_b.move(nodes=[3], translation=(1, 0, 0))
    with pytest.raises(skeletonlab.FailedPrecondition) as info:
        doc_a.redo()
    assert info.value.reason == "REDO_CONFLICT"
    assert info.value.conflicts[0].user == "bob"
    assert info.value.conflicts[0].revision == r.revision


def test_presence_shows_watchers_and_their_selection(shared):
    doc_a, doc_b = shared
    doc_a.select(nodes=[1, 2])
    deadline = time.monotonic() + 10
    while True:
        users = {p.user: p for p in doc_b.presence()}
        if "alice" in users and users["alice"].selected_nodes == [1, 2]:
            break
        assert time.monotonic() < deadline, users
        time.sleep(0.05)
    assert users["alice"].color.startswith("#") and users["alice"].sessions >= 1
    assert "bob" in users


def test_feed_shows_other_users_changes(shared):
    doc_a, doc_b = shared
    with doc_b.watch() as feed:
        events = iter(feed)
        assert next(events).kind == "snapshot"
        doc_a.move(nodes=[3], translation=(0, 0, 1))
        change = next(e for e in events if e.kind == "change")
    assert change.author == "alice" and change.op == "move"
    doc_b.sync(change.revision)
    assert doc_b.nodes[3].position == (3.0, 0.0, 1.0)


def test_comments_of_other_users(shared):
    doc_a, doc_b = shared
    c = doc_a.comment("alice's note", node=2)
    assert c.author == "alice"
    assert [x.text for x in doc_b.comments()] == ["alice's note"]
    with pytest.raises(skeletonlab.PermissionDenied) as info:
        doc_b.edit_comment(c, "bob rewrites it")
    assert info.value.code == "PERMISSION_DENIED"
    reply = doc_b.comment("bob agrees", node=2)
    assert {x.author for x in doc_a.comments()} == {"alice", "bob"}
    assert reply.author == "bob"


def test_selection_is_per_user(shared):
    doc_a, doc_b = shared
    doc_a.select(nodes=[1])
    doc_b.select(nodes=[4, 5])
    assert doc_a.selection().nodes == [1]
    assert doc_b.selection().nodes == [4, 5]
    assert doc_b.selection().user == "bob"


def test_bad_user_name_is_refused(server):
    with skeletonlab.connect(server.address, user="not a name!") as c:
        with pytest.raises(skeletonlab.InvalidArgument):
            c.documents()


def test_token_is_sent_as_bearer_metadata(server):
    # The server without an authentication file ignores tokens; the call works
    # and the client carries the header every call needs once it checks them.
    with skeletonlab.connect(server.address, token="t0k3n") as c:
        assert ("authorization", "Bearer t0k3n") in c._metadata
        assert isinstance(c.documents(), list)


def test_sharing_from_python(shared):
    doc_a, doc_b = shared
    assert doc_a.members() == {"alice": "owner"}
    assert doc_a.share("bob", "viewer") == {"bob": "viewer"}
    assert doc_a.members() == {"alice": "owner", "bob": "viewer"}
    # A role changes in place; bob sees the owner and himself.
    assert doc_a.share("bob", "editor") == {"bob": "editor"}
    assert doc_b.members() == {"alice": "owner", "bob": "editor"}
    doc_a.share("carol")  # viewer by default
    assert doc_a.members()["carol"] == "viewer"
    assert doc_a.unshare("carol") == {"bob": "editor"}
    # Refusals: client-side for a role that is not one, server-side for the
    # owner sharing with themself. (Without an auth file roles restrict
    # nothing; tests/server/clients_access_test.py checks them with one.)
    with pytest.raises(skeletonlab.InvalidArgument) as e:
        doc_a.share("bob", "owner")
    assert e.value.reason == "BAD_PARAMETER"
    with pytest.raises(skeletonlab.InvalidArgument):
        doc_a.share("alice", "viewer")
    assert doc_a.members() == {"alice": "owner", "bob": "editor"}
