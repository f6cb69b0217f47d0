"""The server on a PostgreSQL store, end to end: a real PostgreSQL 15 started
in a temporary folder (initdb, a Unix socket only, no TCP; as the postgres
user when the tests run as root), the real server with --store, the real CLI.
Edits, comments, review marks and undo stacks survive a restart; a second
server on the same database is refused; bad --store arguments are usage
errors. Fails (never skips) when PostgreSQL cannot start."""
import os
import pwd
import shutil
import subprocess
import tempfile
import pytest

from conftest import SERVER, SMALL_SKEL, Cli, ServerProcess, skeleton_of

BINDIR = os.environ.get("SKELETONLAB_POSTGRES_BINDIR", "/usr/lib/postgresql/15/bin")


class Postgres:
    """A throwaway PostgreSQL server; `uri(name)` names a new database on it."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="skl-pg-cli-", dir="/tmp")
        self.user = None
        if os.geteuid() == 0:
            # initdb and postgres refuse root: run them as an unprivileged user.
            for name in ("postgres", "nobody"):
                try:
                    self.user = pwd.getpwnam(name)
                    break
                except KeyError:
                    continue
            os.chown(self.dir, self.user.pw_uid, self.user.pw_gid)
        self.data = os.path.join(self.dir, "data")
        self._run([os.path.join(BINDIR, "initdb"), "-D", self.data, "-A", "trust",
                   "-U", "postgres", "--no-sync", "-E", "UTF8"])
        self._run([os.path.join(BINDIR, "pg_ctl"), "-D", self.data, "-w", "-l",
                   os.path.join(self.dir, "log"), "-o",
                   "-k %s -c listen_addresses= -p 5432" % self.dir, "start"])

    def _run(self, cmd):
        if self.user is not None:
            cmd = ["runuser", "-u", self.user.pw_name, "--"] + cmd
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, "%s failed:\n%s%s" % (cmd[0], p.stdout, p.stderr)
        return p

    def uri(self, name):
        self._run(["psql", "-h", self.dir, "-p", "5432", "-U", "postgres", "-qc",
                   "CREATE DATABASE %s" % name])
        return "postgresql:///%s?host=%s&port=5432&user=postgres" % (name, self.dir)

    def stop(self):
        try:
            self._run([os.path.join(BINDIR, "pg_ctl"), "-D", self.data, "-m", "fast", "stop"])
        finally:
            shutil.rmtree(self.dir, ignore_errors=True)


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
        # A second server on the same database while the first runs: refused.
        server.start()
        second = subprocess.run([SERVER, "--listen", "127.0.0.1:0", "--store", uri],
                                capture_output=True, text=True, timeout=60)
        assert second.returncode == 1, second
        assert "another SkeletonLab server holds this database" in second.stderr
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
            (["--store", "mysql://x"], "postgresql:// URI")):
        p = subprocess.run([SERVER, "--listen", "127.0.0.1:0"] + args, capture_output=True,
                           text=True, timeout=60)
        assert p.returncode == 2 and text in p.stderr, p
    # A database that cannot be reached: the server says so and exits.
    p = subprocess.run([SERVER, "--listen", "127.0.0.1:0", "--store",
                        "postgresql:///nowhere?host=/nonexistent-socket-dir&user=postgres"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and "cannot reach the database" in p.stderr, p
