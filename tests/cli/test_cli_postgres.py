"""The server on a PostgreSQL store, end to end: a real PostgreSQL 15 started
in a temporary folder (initdb, a Unix socket only, no TCP; as the postgres
user when the tests run as root), the real server with --store, the real CLI.
Edits, comments, review marks and undo stacks survive a restart; bad
--store arguments are usage errors (several servers on one database:
tests/python/test_instances.py). Fails (never skips) when PostgreSQL cannot start."""
import os
import subprocess
import sys
import pytest

from conftest import SERVER, SMALL_SKEL, Cli, ServerProcess, skeleton_of

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "testing"))
from postgres_server import Postgres  # noqa: E402


@pytest.fixture(scope="module")
def postgres():
    pg = Postgres()
    yield pg
    pg.stop()


def test_edits_annotations_and_undo_survive_a_restart(postgres, tmp_path):
    uri = postgres.uri("restart")
    server = ServerProcess(store=uri).start()
    try:
        cli = Cli(server.address, str(tmp_path))
        doc = cli.ok("import", cli.write("pg.skel", SMALL_SKEL))["document"]
        cli.ok("apply", doc, "move", "--nodes", "3", "--translation", "1,0,0", user="alice")
        c = cli.ok("comment", doc, "--node", "5", "--text", "stored in postgres", user="bob")
        cli.ok("review", "mark", doc, "--nodes", "0,1", user="carol")
        cli.ok("apply", doc, "remove", "--nodes", "6", user="alice")
        before = cli.ok("info", doc)
        log = cli.ok("log", doc, "--limit", "0")["revisions"]
        server.stop()
        server.start()
        assert cli.ok("info", doc) == before
        assert cli.ok("log", doc, "--limit", "0")["revisions"] == log
        (comment,) = cli.ok("comments", doc)["comments"]
        assert comment["id"] == c["id"] and comment["text"] == "stored in postgres"
        assert cli.ok("review", "status", doc)["coverage"] == {"carol": pytest.approx(2 / 6)}
        # alice's undo stack came back from the database: remove, then move.
        cli.ok("undo", doc, user="alice")
        cli.ok("undo", doc, user="alice")
        nodes, _ = skeleton_of(cli, doc)
        assert 6 in nodes and nodes[3]["x"] == pytest.approx(1.0)
        cli.ok("redo", doc, user="alice")
    finally:
        server.cleanup()


def test_store_arguments_are_checked(postgres):
    uri = postgres.uri("arguments")
    for args, text in (
            (["--store", uri, "--data-dir", "/nonexistent"], "name two stores"),
            (["--store", uri, "--sync", "full"], "synchronous_commit"),
            (["--store", "mysql://x"], "postgresql:// URI"),
            (["--advertise", "127.0.0.1:1"], "sharing a PostgreSQL --store"),
            (["--store", uri, "--advertise", "nocolon"], "HOST:PORT"),
            (["--store", uri, "--lease-seconds", "0"], "0.1 to 600"),
            (["--store", uri, "--listen", "0.0.0.0:0"], "give --advertise")):
        p = subprocess.run([SERVER, "--listen", "127.0.0.1:0"] + args, capture_output=True,
                           text=True, timeout=60)
        assert p.returncode == 2 and text in p.stderr, p
    # A database that cannot be reached: the server says so and exits.
    p = subprocess.run([SERVER, "--listen", "127.0.0.1:0", "--store",
                        "postgresql:///nowhere?host=/nonexistent-socket-dir&user=postgres"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and "cannot reach the database" in p.stderr, p
