"""Tokens, sharing and TLS through the command-line client, against a server
started with an auth file (and, for TLS, a certificate made here with the
openssl command). A server whose --help stops naming the access options fails
here; only the TLS test is skipped, and only when there is no openssl command."""
import os
import shutil
import subprocess

import pytest

from conftest import SERVER, SMALL_SKEL, Cli, ServerProcess


def test_server_help_names_the_access_options():
    r = subprocess.run([SERVER, "--help"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for flag in ("--auth-file", "--tls-cert", "--tls-key", "--tls-client-ca", "add-user"):
        assert flag in r.stdout, "skeletonlab-server --help does not name " + flag


def add_user(auth_file, name):
    r = subprocess.run([SERVER, "add-user", name, "--auth-file", auth_file],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


@pytest.fixture(scope="module")
def auth_server(tmp_path_factory):
    d = tmp_path_factory.mktemp("auth")
    auth = str(d / "users.auth")
    tokens = {name: add_user(auth, name) for name in ("alice", "bob", "carol")}
    s = ServerProcess(["--auth-file", auth])
    # The health check is open to everyone; start() waits for it.
    s.start()
    yield s, tokens, str(d)
    s.cleanup()


def test_token_is_required_and_checked(auth_server):
    s, tokens, d = auth_server
    cli = Cli(s.address, d)
    err, r = cli.refused("list", code="UNAUTHENTICATED")
    assert "--token" in r.err
    err, r = cli.refused("--token", "not-a-token", "list", code="UNAUTHENTICATED")
    assert cli.ok("--token", tokens["alice"], "list")["documents"] == []
    # The token also comes from the environment.
    r = cli.run("list", env={"SKELETONLAB_TOKEN": tokens["alice"]})
    assert r.rc == 0, repr(r)


def test_share_roles(auth_server):
    s, tokens, d = auth_server
    cli = Cli(s.address, d)
    alice = ["--token", tokens["alice"]]
    bob = ["--token", tokens["bob"]]
    carol = ["--token", tokens["carol"]]
    doc = cli.ok(*alice, "import", cli.write("shared.skel", SMALL_SKEL))["document"]
    # Nobody else can see it.
    cli.refused(*bob, "info", doc, code="NOT_FOUND")
    assert doc not in [x["id"] for x in cli.ok(*bob, "list")["documents"]]

    j = cli.ok(*alice, "share", doc, "bob", "viewer")
    assert {"document", "user", "role", "shares"} <= set(j)
    assert j["shares"] == [{"user": "bob", "role": "viewer"}]
    assert cli.ok(*alice, "info", doc)["shares"] == [{"user": "bob", "role": "viewer"}]
    info = cli.ok(*bob, "info", doc)
    assert (info["role"], info["owner"]) == ("viewer", "alice")
    # A viewer reads and comments but does not edit.
    err, r = cli.refused(*bob, "apply", doc, "remove", "--nodes", "5", code="PERMISSION_DENIED")
    assert "owner" in r.err  # says whom to ask
    assert cli.ok(*bob, "comment", doc, "--node", "5", "--text", "why this leaf?")["author"] == "bob"
    # A viewer reviews and copies: both are reads, and neither makes a revision.
    rev = cli.ok(*alice, "info", doc)["revision"]
    assert cli.ok(*bob, "review", "mark", doc, "--nodes", "5")["marked"] == [5]
    j = cli.ok(*bob, "apply", doc, "copy", "--nodes", "4,5", "--source", "4")
    assert j["committed"] is False and j["revision"] == rev
    assert cli.ok(*alice, "info", doc)["revision"] == rev
    # The hint on someone else's comment says who may edit it.
    c = cli.ok(*alice, "comment", doc, "--node", "4", "--text", "alice's note")
    err, r = cli.refused(*bob, "comment", doc, "--edit", c["id"], "--text", "x",
                         code="PERMISSION_DENIED")
    assert err["reason"] == "NOT_AUTHOR" and "only a comment's author can edit it" in r.err
    # Only the owner shares.
    err, r = cli.refused(*bob, "share", doc, "carol", "viewer", code="PERMISSION_DENIED")
    assert "only the document's owner can share or delete it" in r.err

    j = cli.ok(*alice, "share", doc, "bob", "editor")
    assert j["shares"] == [{"user": "bob", "role": "editor"}]
    assert cli.ok(*bob, "apply", doc, "remove", "--nodes", "5")["revision"] == 1
    cli.refused(*bob, "delete", doc, code="PERMISSION_DENIED")

    j = cli.ok(*alice, "share", doc, "bob", "none")
    assert j["role"] is None and j["shares"] == []
    cli.refused(*bob, "info", doc, code="NOT_FOUND")
    cli.refused(*carol, "share", doc, "bob", "viewer", code="NOT_FOUND")
    err, r = cli.refused(*alice, "share", doc, "nobody", "viewer", code="NOT_FOUND")
    assert err["reason"] == "UNKNOWN_USER"


def make_certificates(d):
    """A CA and a server certificate for 127.0.0.1 / localhost, and a client one."""
    def run(*args):
        r = subprocess.run(["openssl"] + list(args), capture_output=True, text=True, cwd=d)
        assert r.returncode == 0, r.stderr

    run("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out", "ca.pem",
        "-days", "2", "-subj", "/CN=skeletonlab test CA")
    with open(os.path.join(d, "san.ext"), "w") as f:
        f.write("subjectAltName=DNS:localhost,IP:127.0.0.1\n")
    for name in ("server", "client"):
        run("req", "-newkey", "rsa:2048", "-nodes", "-keyout", name + ".key", "-out",
            name + ".csr", "-subj", "/CN=" + ("localhost" if name == "server" else "client"))
        run("x509", "-req", "-in", name + ".csr", "-CA", "ca.pem", "-CAkey", "ca.key",
            "-CAcreateserial", "-out", name + ".pem", "-days", "2", "-extfile", "san.ext")
    return {k: os.path.join(d, k) for k in ("ca.pem", "server.pem", "server.key", "client.pem",
                                            "client.key")}


@pytest.mark.skipif(not shutil.which("openssl"), reason="needs the openssl command")
def test_tls_and_client_certificates(tmp_path):
    d = str(tmp_path)
    certs = make_certificates(d)
    auth = os.path.join(d, "users.auth")
    token = add_user(auth, "alice")
    s = ServerProcess(["--auth-file", auth, "--tls-cert", certs["server.pem"], "--tls-key",
                       certs["server.key"], "--tls-client-ca", certs["ca.pem"]])
    s.address = "localhost:%d" % s.port
    # start() checks health without TLS options, so start by hand.
    import time
    s.proc = subprocess.Popen(
        [SERVER, "--listen", "127.0.0.1:%d" % s.port, "--data-dir", os.path.join(s.dir, "data"),
         "--log-level", "warning"] + s.extra_args,
        stdout=subprocess.DEVNULL, stderr=open(s.log_path, "ab"))
    try:
        cli = Cli(s.address, d)
        tls = ["--tls-ca", certs["ca.pem"], "--tls-cert", certs["client.pem"], "--tls-key",
               certs["client.key"], "--token", token]
        deadline = time.time() + 30
        while time.time() < deadline:
            r = cli.run(*tls, "--timeout", "2", "health")
            if r.rc == 0:
                break
            time.sleep(0.2)
        assert r.rc == 0, repr(r) + s.log()
        assert r.json["status"] == "SERVING"
        assert cli.ok(*tls, "list")["documents"] == []
        # Without TLS, or without the client certificate, the call fails.
        r = cli.run("--token", token, "--timeout", "3", "list")
        assert r.rc == 1 and r.json["error"]["code"] in ("UNAVAILABLE", "DEADLINE_EXCEEDED")
        r = cli.run("--tls-ca", certs["ca.pem"], "--token", token, "--timeout", "3", "list")
        assert r.rc == 1, repr(r)
    finally:
        s.cleanup()
