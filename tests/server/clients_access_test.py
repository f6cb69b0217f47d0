"""The clients' token and TLS options against a real skeletonlab-server with an
auth file and mutual TLS: the command-line client (on the C++ client library)
and the Python package. Each client must reach the server with a token, a
trusted CA and a client certificate, and must be refused without them.

Environment (set by tests/server/CMakeLists.txt through CTest):
    SKELETONLAB_SERVER_BIN  the skeletonlab-server executable
    SKELETONLAB_CLI         the skeletonlab executable
    SKELETONLAB_TEST_CERTS  the skeletonlab_test_certs executable
    PYTHONPATH              the build tree's python/ folder
"""

import json
import os
import socket
import subprocess
import tempfile
import time

import pytest

import skeletonlab


def _env(name):
    value = os.environ.get(name)
    if not value:
        pytest.skip(f"{name} is not set; run through ctest")
    return value


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _add_user(server_bin, auth_file, name):
    out = subprocess.run([server_bin, "add-user", name, "--auth-file", auth_file],
                         check=True, capture_output=True, text=True)
    return out.stdout.strip()


class Server:
    def __init__(self):
        self.dir = tempfile.TemporaryDirectory(prefix="skeletonlab-clients-")
        root = self.dir.name
        self.certs = {n: os.path.join(root, n) for n in
                      ("ca.pem", "server.pem", "server.key", "client.pem", "client.key",
                       "stranger.pem", "stranger.key")}
        subprocess.run([_env("SKELETONLAB_TEST_CERTS"), root], check=True)
        server_bin = _env("SKELETONLAB_SERVER_BIN")
        self.auth = os.path.join(root, "users")
        self.tokens = {u: _add_user(server_bin, self.auth, u) for u in ("alice", "bob", "carol")}
        self.port = _free_port()
        self.address = f"localhost:{self.port}"
        self.log_path = os.path.join(root, "server.log")
        log = open(self.log_path, "wb")
        self.process = subprocess.Popen(
            [server_bin, "--listen", f"127.0.0.1:{self.port}", "--data-dir",
             os.path.join(root, "data"), "--auth-file", self.auth,
             "--tls-cert", self.certs["server.pem"], "--tls-key", self.certs["server.key"],
             "--tls-client-ca", self.certs["ca.pem"]],
            stdout=log, stderr=subprocess.STDOUT)
        log.close()
        deadline = time.monotonic() + 30
        while True:
            if self.process.poll() is not None:
                raise RuntimeError(f"the server exited:\n{self.log()}")
            try:
                with self.python("alice") as probe:
                    if probe.health() == "SERVING":
                        return
            except skeletonlab.Error:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"the server did not come up:\n{self.log()}")
            time.sleep(0.1)

    def log(self):
        with open(self.log_path, errors="replace") as f:
            return f.read()

    def python(self, who, **overrides):
        options = dict(token=self.tokens.get(who), ca_file=self.certs["ca.pem"],
                       cert_file=self.certs["client.pem"], key_file=self.certs["client.key"],
                       timeout=10)
        options.update(overrides)
        return skeletonlab.connect(self.address, **options)

    def cli(self, user, *args, tls=True, client_cert=True, token=True, env=None):
        command = [_env("SKELETONLAB_CLI"), "--server", self.address, "--json"]
        if tls:
            command += ["--tls-ca", self.certs["ca.pem"]]
        if client_cert:
            command += ["--tls-cert", self.certs["client.pem"], "--tls-key",
                        self.certs["client.key"]]
        if token and user:
            command += ["--token", self.tokens[user]]
        run_env = dict(os.environ)
        run_env.pop("SKELETONLAB_TOKEN", None)
        run_env.update(env or {})
        return subprocess.run(command + list(args), capture_output=True, text=True,
                              timeout=60, env=run_env)

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(20)
        except subprocess.TimeoutExpired:
            self.process.kill()
        self.dir.cleanup()


@pytest.fixture(scope="module")
def server():
    s = Server()
    yield s
    s.stop()


def _skel_file(tmp_path):
    path = tmp_path / "chain.swc"
    path.write_text("1 0 0 0 0 0.5 -1\n2 0 1 0 0 0.5 1\n3 0 2 0 0 0.5 2\n")
    return str(path)


def test_cli_with_token_and_client_certificate(server, tmp_path):
    r = server.cli("alice", "import", _skel_file(tmp_path))
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)["document"]
    r = server.cli("alice", "list")
    assert r.returncode == 0, r.stderr
    assert doc in [d["id"] for d in json.loads(r.stdout)["documents"]]
    r = server.cli("alice", "apply", doc, "move", "--nodes", "1", "--translation", "0,0,1")
    assert r.returncode == 0, r.stderr
    # The token from the environment works like --token.
    r = server.cli("alice", "info", doc, token=False,
                   env={"SKELETONLAB_TOKEN": server.tokens["alice"]})
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["revision"] == 1
    # Health needs no token.
    r = server.cli(None, "health")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["status"] == "SERVING"


def test_cli_refusals(server, tmp_path):
    r = server.cli("alice", "import", _skel_file(tmp_path))
    doc = json.loads(r.stdout)["document"]
    # No token, a wrong token: UNAUTHENTICATED, exit status 1.
    r = server.cli("alice", "list", token=False)
    assert r.returncode == 1
    assert "UNAUTHENTICATED" in r.stderr
    r = server.cli("alice", "list", token=False, env={"SKELETONLAB_TOKEN": "skl1.alice.nope"})
    assert r.returncode == 1
    assert "UNAUTHENTICATED" in r.stderr
    # Bob cannot see Alice's document.
    r = server.cli("bob", "info", doc)
    assert r.returncode == 1
    assert "NOT_FOUND" in r.stderr
    # Without a client certificate, or without TLS, there is no connection.
    r = server.cli("alice", "list", client_cert=False)
    assert r.returncode == 1
    assert "UNAVAILABLE" in r.stderr
    r = server.cli("alice", "list", tls=False, client_cert=False)
    assert r.returncode == 1
    assert "UNAVAILABLE" in r.stderr


def test_cli_share(server, tmp_path):
    r = server.cli("alice", "import", _skel_file(tmp_path))
    doc = json.loads(r.stdout)["document"]
    r = server.cli("alice", "share", doc, "bob", "viewer")
    assert r.returncode == 0, r.stderr
    r = server.cli("bob", "info", doc)
    assert r.returncode == 0, r.stderr
    r = server.cli("bob", "apply", doc, "move", "--nodes", "1", "--translation", "0,0,1")
    assert r.returncode == 1
    assert "PERMISSION_DENIED" in r.stderr
    r = server.cli("bob", "share", doc, "carol", "viewer")
    assert r.returncode == 1
    assert "PERMISSION_DENIED" in r.stderr
    r = server.cli("alice", "share", doc, "bob", "none")
    assert r.returncode == 0, r.stderr
    r = server.cli("bob", "info", doc)
    assert r.returncode == 1
    assert "NOT_FOUND" in r.stderr


def test_python_with_token_and_client_certificate(server):
    with server.python("alice") as alice:
        doc = alice.create(name="py", nodes=[(0, (0, 0, 0), 0.5), (1, (1, 0, 0), 0.5)],
                           links=[(0, 1)])
        doc.move(nodes=[1], translation=(0, 0, 1))
        assert doc.revision == 1
        assert doc.id in [d.id for d in alice.documents()]
        doc_id = doc.id
    with server.python("bob") as bob:
        with pytest.raises(skeletonlab.NotFound):
            bob.open(doc_id)
        assert doc_id not in [d.id for d in bob.documents()]


def test_python_refusals(server):
    os.environ.pop("SKELETONLAB_TOKEN", None)
    with server.python("alice", token=None) as anonymous:
        with pytest.raises(skeletonlab.Unauthenticated):
            anonymous.documents()
        assert anonymous.health() == "SERVING"
    with server.python("alice", token=server.tokens["alice"] + "x") as wrong:
        with pytest.raises(skeletonlab.Unauthenticated):
            wrong.documents()
    with server.python("alice", cert_file=None, key_file=None) as no_cert:
        with pytest.raises(skeletonlab.Unavailable):
            no_cert.documents()
    with server.python("alice", cert_file=server.certs["stranger.pem"],
                       key_file=server.certs["stranger.key"]) as foreign:
        with pytest.raises(skeletonlab.Unavailable):
            foreign.documents()
    # The user-name option does not override the token.
    with server.python("bob", user="alice") as bob:
        doc = bob.create(name="bob's")
        assert doc.info().owner == "bob"


def test_python_sharing(server):
    with server.python("alice") as alice:
        doc = alice.create(name="shared from python",
                           nodes=[(0, (0, 0, 0), 0.5), (1, (1, 0, 0), 0.5)], links=[(0, 1)])
        assert doc.share("bob", "viewer") == {"bob": "viewer"}
        assert doc.members() == {"alice": "owner", "bob": "viewer"}
        doc_id = doc.id
    with server.python("bob") as bob:
        d = bob.open(doc_id, live=False)
        # A viewer reviews and copies (reads), but neither edits nor shares.
        assert d.review(nodes=[0]).coverage == {"bob": 0.5}
        with pytest.raises(skeletonlab.PermissionDenied):
            d.move(nodes=[1], translation=(0, 0, 1))
        with pytest.raises(skeletonlab.PermissionDenied):
            d.share("carol", "viewer")
    with server.python("alice") as alice:
        d = alice.open(doc_id, live=False)
        assert d.unshare("bob") == {}
        assert d.members() == {"alice": "owner"}
    with server.python("bob") as bob:
        with pytest.raises(skeletonlab.NotFound):
            bob.open(doc_id)
