"""Fixtures for the command-line client's tests: a real skeletonlab-server
process on a free port with a temporary data directory, and a runner for the
real `skeletonlab` binary.

Environment (set by tests/cli/CMakeLists.txt):
  SKELETONLAB_CLI         the skeletonlab binary
  SKELETONLAB_SERVER_BIN  the skeletonlab-server binary
  SKELETONLAB_TEST_DATA   tests/data
"""
import json
import os
import shutil
import socket
import subprocess
import tempfile
import time

import pytest

CLI = os.environ.get("SKELETONLAB_CLI", "skeletonlab")
SERVER = os.environ.get("SKELETONLAB_SERVER_BIN", "skeletonlab-server")
DATA = os.environ.get("SKELETONLAB_TEST_DATA",
                      os.path.join(os.path.dirname(__file__), "..", "data"))


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ServerProcess:
    """A server on the embedded store in a temporary folder, or with `store`
    (a postgresql:// URI) on that database."""

    def __init__(self, extra_args=(), store=None):
        self.dir = tempfile.mkdtemp(prefix="skeletonlab-cli-test-")
        self.store = store
        self.port = free_port()
        self.address = "127.0.0.1:%d" % self.port
        self.log_path = os.path.join(self.dir, "server.log")
        self.extra_args = list(extra_args)
        self.proc = None

    def start(self):
        log = open(self.log_path, "ab")
        self.proc = subprocess.Popen(
            [SERVER, "--listen", self.address] +
            (["--store", self.store] if self.store else
             ["--data-dir", os.path.join(self.dir, "data")]) +
            ["--log-level", "warning"] + self.extra_args,
            stdout=log, stderr=log, stdin=subprocess.DEVNULL)
        deadline = time.time() + 30
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError("skeletonlab-server exited with %s:\n%s" %
                                   (self.proc.returncode, self.log()))
            r = subprocess.run([CLI, "--server", self.address, "--timeout", "2", "health"],
                               capture_output=True, text=True)
            if r.returncode == 0:
                return self
            time.sleep(0.1)
        raise RuntimeError("skeletonlab-server did not become healthy:\n" + self.log())

    def log(self):
        try:
            with open(self.log_path, "r", errors="replace") as f:
                return f.read()[-4000:]
        except OSError:
            return ""

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def cleanup(self):
        self.stop()
        shutil.rmtree(self.dir, ignore_errors=True)


class Result:
    def __init__(self, proc):
        self.rc = proc.returncode
        self.out = proc.stdout
        self.err = proc.stderr

    @property
    def json(self):
        try:
            return json.loads(self.out)
        except ValueError as e:
            raise AssertionError("stdout is not one JSON object (%s):\n%s\nstderr:\n%s" %
                                 (e, self.out, self.err))

    def __repr__(self):
        return "rc=%d\nstdout:\n%s\nstderr:\n%s" % (self.rc, self.out, self.err)


class Cli:
    """Runs the skeletonlab binary against one server."""

    def __init__(self, address, tmp):
        self.address = address
        self.tmp = tmp

    def run(self, *args, json_out=True, user=None, stdin=None, timeout=120, env=None,
            server=True):
        cmd = [CLI]
        if server:
            cmd += ["--server", self.address]
        if json_out:
            cmd.append("--json")
        if user:
            cmd += ["--user", user]
        cmd += [str(a) for a in args]
        e = dict(os.environ)
        e.pop("SKELETONLAB_SERVER", None)
        e.pop("SKELETONLAB_TOKEN", None)
        if env:
            e.update(env)
        p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=timeout,
                           env=e)
        return Result(p)

    def ok(self, *args, **kw):
        """Runs with --json, asserts exit status 0 and returns the object."""
        r = self.run(*args, **kw)
        assert r.rc == 0, repr(r)
        return r.json

    def refused(self, *args, code=None, **kw):
        """Runs with --json, asserts exit status 1 and returns the error."""
        r = self.run(*args, **kw)
        assert r.rc == 1, repr(r)
        err = r.json["error"]
        if code:
            assert err["code"] == code, repr(r)
            assert code in r.err, repr(r)
        return err, r

    def usage(self, *args, **kw):
        r = self.run(*args, **kw)
        assert r.rc == 2, repr(r)
        assert r.err.strip(), repr(r)
        return r

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path


@pytest.fixture(scope="session")
def server():
    s = ServerProcess().start()
    yield s
    s.cleanup()


@pytest.fixture(scope="session")
def cli(server, tmp_path_factory):
    return Cli(server.address, str(tmp_path_factory.mktemp("cli")))


def data(*parts):
    return os.path.join(DATA, *parts)


# A small hand-made skeleton in the native .skel format (ids 0..6):
#
#        3
#        |
#   0 -- 1 -- 2 -- 4 -- 5
#                  |
#                  6
# 1 and 4 are branching nodes; 2 is a joint; 0, 3, 5, 6 are leaves.
SMALL_SKEL = """ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
7
0 0 0 0 0.2 1 1
1 1 0 0 0.2 3 0 2 3
2 2 0 0 0.2 2 1 4
3 1 1 0 0.2 1 1
4 3 0 0 0.2 3 2 5 6
5 4 0 0 0.2 1 4
6 3 -1 0 0.2 1 4
"""


@pytest.fixture
def small_doc(cli):
    """A fresh document holding SMALL_SKEL; returns its id."""
    path = cli.write("small.skel", SMALL_SKEL)
    return cli.ok("import", path, "--name", "small")["document"]


def skeleton_of(cli, doc):
    """The document's nodes {id: node} and links {(a, b)}, from a watch snapshot."""
    r = cli.run("watch", doc, "--count", "1", "--skeleton", "--only", "snapshot")
    assert r.rc == 0, repr(r)
    snap = json.loads(r.out.splitlines()[0])
    assert snap["event"] == "snapshot"
    nodes = {n["id"]: n for n in snap["skeleton"]["nodes"]}
    links = {tuple(l) for l in snap["skeleton"]["links"]}
    return nodes, links
