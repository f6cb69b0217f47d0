"""Fixtures for the Python client's tests: a real skeletonlab-server process
per test module (free port, temporary data directory) and test skeletons.

Environment (set by tests/python/CMakeLists.txt through CTest):
    SKELETONLAB_SERVER_BIN  the skeletonlab-server executable
    SKELETONLAB_TEST_DATA   the repository's tests/data folder
    SKELETONLAB_EXAMPLES    client/python/examples
    SKELETONLAB_PYTHON_DIR  the build tree's python/ folder (the package built by CMake)
    PYTHONPATH              the build tree's python/ folder
"""

import math
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time

import pytest

import skeletonlab


def _env_path(name):
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set; run these tests through ctest "
                           f"(tests/python/CMakeLists.txt sets it)")
    return value


def free_port():
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ServerProcess:
    """A skeletonlab-server child process on a free port and a data directory
    (its log lives there), on the embedded store in it or, with `store` (a
    postgresql:// URI), on that database."""

    def __init__(self, data_dir, extra_args=(), store=None):
        self.binary = _env_path("SKELETONLAB_SERVER_BIN")
        self.data_dir = data_dir
        self.store = store
        self.extra_args = list(extra_args)
        self.port = free_port()
        self.address = f"127.0.0.1:{self.port}"
        self.process = None
        self.log_path = os.path.join(data_dir, "server.log")

    def start(self, timeout=30.0):
        log = open(self.log_path, "ab")
        self.process = subprocess.Popen(
            [self.binary, "--listen", self.address,
             *(["--store", self.store] if self.store else ["--data-dir", self.data_dir]),
             "--log-level", "warning", *self.extra_args],
            stdout=log, stderr=subprocess.STDOUT)
        log.close()
        deadline = time.monotonic() + timeout
        with skeletonlab.connect(self.address) as probe:
            while True:
                if self.process.poll() is not None:
                    raise RuntimeError(f"skeletonlab-server exited with {self.process.returncode}:"
                                       f"\n{self.log()}")
                try:
                    if probe.health() == "SERVING":
                        return
                except skeletonlab.Error:
                    pass
                if time.monotonic() > deadline:
                    raise RuntimeError(f"skeletonlab-server did not come up:\n{self.log()}")
                time.sleep(0.05)

    def stop(self, sig=signal.SIGTERM, timeout=20.0):
        if self.process is None or self.process.poll() is not None:
            return
        self.process.send_signal(sig)
        try:
            self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()

    def restart(self):
        self.stop()
        self.start()

    def log(self):
        try:
            with open(self.log_path, "rb") as f:
                return f.read().decode("utf-8", "replace")[-4000:]
        except OSError:
            return ""


def start_server(extra_args=(), store=None):
    data_dir = tempfile.mkdtemp(prefix="skeletonlab-pytest-")
    server = ServerProcess(data_dir, extra_args, store=store)
    server.start()
    return server


def stop_server(server):
    server.stop()
    shutil.rmtree(server.data_dir, ignore_errors=True)


@pytest.fixture(scope="module")
def server():
    """One server process for the test module."""
    s = start_server()
    yield s
    stop_server(s)


@pytest.fixture
def client(server):
    """A client of the module's server, as the default user."""
    c = skeletonlab.connect(server.address)
    yield c
    c.close()


@pytest.fixture
def star(client):
    """A star: branching node 0, arms 1-2-3 (+x), 4-5-6 (+y), 7-8-9 (+z)."""
    nodes, links = star_nodes()
    doc = client.create("star", nodes=nodes, links=links)
    yield doc
    doc.close()


@pytest.fixture
def connect_as(server):
    """connect_as(user) -> a client acting as `user`; closed after the test."""
    clients = []

    def make(user=None):
        c = skeletonlab.connect(server.address, user=user)
        clients.append(c)
        return c

    yield make
    for c in clients:
        c.close()


def data_path(*parts):
    """A path under the repository's tests/data folder."""
    return os.path.join(_env_path("SKELETONLAB_TEST_DATA"), *parts)


def examples_dir():
    return _env_path("SKELETONLAB_EXAMPLES")


# ------------------------------------------------------------------ skeletons

def star_nodes(arms=3, length=3, radius=0.1):
    """A branching node 0 at the origin with `arms` straight arms of `length`
    nodes along +x, +y, +z (then -x, ...), spacing 1: ids 1..arms*length in
    arm order; returns (nodes, links)."""
    directions = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)]
    nodes = [(0, (0.0, 0.0, 0.0), radius)]
    links = []
    nid = 1
    for arm in range(arms):
        d = directions[arm]
        previous = 0
        for step in range(1, length + 1):
            nodes.append((nid, (d[0] * step, d[1] * step, d[2] * step), radius))
            links.append((previous, nid))
            previous = nid
            nid += 1
    return nodes, links


def chain_nodes(n, radius=0.1, spacing=1.0):
    """A chain 0-1-...-(n-1) along +x."""
    nodes = [(i, (i * spacing, 0.0, 0.0), radius) for i in range(n)]
    links = [(i, i + 1) for i in range(n - 1)]
    return nodes, links


def expect_replica_matches_server(doc, timeout=30.0):
    """Waits for the replica to reach the server's revision and checks it node
    for node against a fresh read of the document."""
    doc.sync(timeout=timeout)
    fresh = doc.skeleton()
    mine = doc.snapshot()
    assert mine.revision == fresh.revision
    assert dict(mine.nodes) == dict(fresh.nodes)
    assert set(mine.links) == set(fresh.links)
    return fresh


def close_to(p, q, tol=1e-9):
    return all(math.isclose(a, b, abs_tol=tol) for a, b in zip(p, q))
