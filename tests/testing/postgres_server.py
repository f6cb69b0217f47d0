"""A throwaway PostgreSQL 15 for the Python-driven tests (the CLI's and the
Python package's): initdb into a temporary folder, a Unix socket only (no
TCP), run as the postgres user (or nobody) when the tests run as root; every
test database is created on it, and it is stopped and removed at the end.
(The C++ tests have the same in tests/testing/postgres_server.h.)"""
import os
import pwd
import shutil
import subprocess
import tempfile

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
