"""Connection options of skeletonlab.connect that the server does not check
yet: TLS with a CA file, client certificates, and the bearer token. They are
exercised against a small gRPC server with TLS that records what arrives
(a stand-in until skeletonlab-server checks tokens and certificates)."""

import concurrent.futures
import os
import shutil
import subprocess

import grpc
import pytest

import skeletonlab
from skeletonlab._proto.v1 import documents_pb2

pytestmark = pytest.mark.skipif(shutil.which("openssl") is None,
                                reason="needs the openssl command to make test certificates")


def _openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


@pytest.fixture(scope="module")
def certificates(tmp_path_factory):
    """A CA, a server certificate for localhost / 127.0.0.1, a client certificate."""
    d = tmp_path_factory.mktemp("certs")
    _openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out",
             "ca.pem", "-days", "2", "-subj", "/CN=skeletonlab-test-ca", cwd=d)
    (d / "san.ext").write_text("subjectAltName=DNS:localhost,IP:127.0.0.1\n")
    for name in ("server", "client"):
        cn = "localhost" if name == "server" else "alice"
        _openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}.key", "-out",
                 f"{name}.csr", "-subj", f"/CN={cn}", cwd=d)
        _openssl("x509", "-req", "-in", f"{name}.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
                 "-CAcreateserial", "-out", f"{name}.pem", "-days", "2", "-extfile", "san.ext",
                 cwd=d)
    return d


@pytest.fixture
def tls_server(certificates):
    """A TLS gRPC server answering ListDocuments; `seen` records each call's
    metadata and the client certificate's common name."""
    seen = []

    def list_documents(request, context):
        metadata = dict(context.invocation_metadata())
        peer = context.auth_context().get("x509_common_name", [b""])[0].decode()
        seen.append((metadata, peer))
        return documents_pb2.ListDocumentsResponse(
            documents=[documents_pb2.Document(id="d1", name="over tls", nodes=3)])

    handler = grpc.method_handlers_generic_handler("skeletonlab.v1.DocumentService", {
        "ListDocuments": grpc.unary_unary_rpc_method_handler(
            list_documents,
            request_deserializer=documents_pb2.ListDocumentsRequest.FromString,
            response_serializer=documents_pb2.ListDocumentsResponse.SerializeToString)})
    server = grpc.server(concurrent.futures.ThreadPoolExecutor(max_workers=2))
    server.add_generic_rpc_handlers((handler,))
    read = lambda name: (certificates / name).read_bytes()  # noqa: E731
    credentials = grpc.ssl_server_credentials([(read("server.key"), read("server.pem"))],
                                              root_certificates=read("ca.pem"),
                                              require_client_auth=True)
    port = server.add_secure_port("127.0.0.1:0", credentials)
    server.start()
    yield f"127.0.0.1:{port}", seen
    server.stop(None)


def test_tls_with_client_certificate_and_token(certificates, tls_server):
    address, seen = tls_server
    with skeletonlab.connect(address, token="s3cret", user="alice",
                             ca_file=os.fspath(certificates / "ca.pem"),
                             cert_file=os.fspath(certificates / "client.pem"),
                             key_file=os.fspath(certificates / "client.key"),
                             server_name="localhost") as client:
        docs = client.documents()
    assert [(d.id, d.name, d.nodes) for d in docs] == [("d1", "over tls", 3)]
    metadata, peer = seen[0]
    assert metadata["authorization"] == "Bearer s3cret"
    assert metadata["x-skeletonlab-user"] == "alice"
    assert peer == "alice"


def test_token_from_the_environment(certificates, tls_server, monkeypatch):
    address, seen = tls_server
    monkeypatch.setenv("SKELETONLAB_TOKEN", "from-env")
    with skeletonlab.connect(address, ca_file=os.fspath(certificates / "ca.pem"),
                             cert_file=os.fspath(certificates / "client.pem"),
                             key_file=os.fspath(certificates / "client.key")) as client:
        client.documents()
    assert seen[0][0]["authorization"] == "Bearer from-env"
    assert "x-skeletonlab-user" not in seen[0][0]


def test_tls_without_the_required_client_certificate_fails(certificates, tls_server):
    address, seen = tls_server
    with skeletonlab.connect(address, ca_file=os.fspath(certificates / "ca.pem"),
                             timeout=10) as client:
        with pytest.raises(skeletonlab.Unavailable):
            client.documents()
    assert seen == []


def test_tls_with_an_untrusted_server_fails(tls_server, tmp_path):
    address, seen = tls_server
    with skeletonlab.connect(address, tls=True, timeout=10) as client:  # system roots only
        with pytest.raises(skeletonlab.Unavailable):
            client.documents()
    assert seen == []


def test_certificate_needs_its_key():
    with pytest.raises(skeletonlab.InvalidArgument):
        skeletonlab.connect("127.0.0.1:1", cert_file="client.pem")
