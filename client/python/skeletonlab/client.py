"""Client: the connection to a skeletonlab-server and the calls that are not
about one open document (listing, creating, importing, meshes, extraction).
"""

import os
from typing import Callable, List, Optional

import grpc

from skeletonlab import errors
from skeletonlab._proto.v1 import collaboration_pb2_grpc
from skeletonlab._proto.v1 import documents_pb2
from skeletonlab._proto.v1 import documents_pb2_grpc
from skeletonlab._proto.v1 import editing_pb2
from skeletonlab._proto.v1 import editing_pb2_grpc
from skeletonlab._proto.v1 import history_pb2_grpc
from skeletonlab._proto.v1 import meshes_pb2
from skeletonlab._proto.v1 import meshes_pb2_grpc
from skeletonlab.document import Document
from skeletonlab.errors import bad_parameter
from skeletonlab.model import (DocumentInfo, ImportReport, Mesh, MeshData, Progress,
                               build_skeleton, format_value)

__all__ = ["Client", "connect", "DEFAULT_ADDRESS"]

#: Where the server listens by default.
DEFAULT_ADDRESS = "127.0.0.1:50051"
#: Bytes per message when streaming a file to the server.
CHUNK_BYTES = 1 << 20
_HEALTH = ["UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN"]


def connect(address: Optional[str] = None, token: Optional[str] = None,
            user: Optional[str] = None, *, tls: bool = False, ca_file: Optional[str] = None,
            cert_file: Optional[str] = None, key_file: Optional[str] = None,
            server_name: Optional[str] = None, timeout: Optional[float] = None) -> "Client":
    """Connects to a SkeletonLab server and returns a :class:`Client`.

    Args:
        address: "host:port" or "unix:PATH"; default ``$SKELETONLAB_SERVER``,
            else 127.0.0.1:50051.
        token: sent as ``authorization: Bearer TOKEN`` on every call; default
            ``$SKELETONLAB_TOKEN``.
        user: a user name for a server running without authentication (sent
            as ``x-skeletonlab-user``, like the CLI's ``--user``).
        tls: use TLS with the system's root certificates (implied by ca_file,
            cert_file).
        ca_file: PEM file of the certificate authority to trust.
        cert_file, key_file: PEM client certificate and key, for servers that
            ask for client certificates (both or neither).
        server_name: the name to check the server's certificate against, when
            it differs from the address's host.
        timeout: default deadline in seconds for unary calls (None: none).

    The connection is made lazily: a server that is down shows as
    :class:`skeletonlab.Unavailable` on the first call (or use
    :meth:`Client.wait_ready`).
    """
    return Client(address, token, user, tls=tls, ca_file=ca_file, cert_file=cert_file,
                  key_file=key_file, server_name=server_name, timeout=timeout)


def _read(path: Optional[str]) -> Optional[bytes]:
    if path is None:
        return None
    with open(path, "rb") as f:
        return f.read()


class Client:
    """A connection to a skeletonlab-server (see :func:`connect`).

    Thread-safe: several threads may share one client. Use it as a context
    manager, or call :meth:`close`, to release the connection and stop the
    replicas of the documents it opened.
    """

    def __init__(self, address=None, token=None, user=None, *, tls=False, ca_file=None,
                 cert_file=None, key_file=None, server_name=None, timeout=None):
        self.address = address or os.environ.get("SKELETONLAB_SERVER") or DEFAULT_ADDRESS
        token = token if token is not None else os.environ.get("SKELETONLAB_TOKEN")
        self.user = user
        self.timeout = timeout
        metadata = []
        if user:
            metadata.append(("x-skeletonlab-user", str(user)))
        if token:
            metadata.append(("authorization", f"Bearer {token}"))
        self._metadata = tuple(metadata)
        options = [("grpc.max_receive_message_length", -1),
                   ("grpc.max_send_message_length", 64 << 20)]
        if server_name:
            options.append(("grpc.ssl_target_name_override", server_name))
        if (cert_file is None) != (key_file is None):
            raise bad_parameter("a client certificate needs both cert_file and key_file")
        if tls or ca_file or cert_file:
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_read(ca_file), private_key=_read(key_file),
                certificate_chain=_read(cert_file))
            self._channel = grpc.secure_channel(self.address, credentials, options)
        else:
            self._channel = grpc.insecure_channel(self.address, options)
        self._documents = documents_pb2_grpc.DocumentServiceStub(self._channel)
        self._edits = editing_pb2_grpc.EditServiceStub(self._channel)
        self._history = history_pb2_grpc.HistoryServiceStub(self._channel)
        self._collaboration = collaboration_pb2_grpc.CollaborationServiceStub(self._channel)
        self._meshes = meshes_pb2_grpc.MeshServiceStub(self._channel)
        self._opened: List[Document] = []

    def __repr__(self) -> str:
        who = f" as {self.user}" if self.user else ""
        return f"<skeletonlab.Client {self.address}{who}>"

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Stops the replicas of the documents opened here and closes the connection."""
        for doc in list(self._opened):
            doc.close()
        self._opened.clear()
        self._channel.close()

    def _track(self, doc: Document) -> None:
        if doc not in self._opened:
            self._opened.append(doc)

    def _forget(self, doc: Document) -> None:
        if doc in self._opened:
            self._opened.remove(doc)

    # ------------------------------------------------------------ plumbing

    def _call(self, method, request, timeout=None):
        try:
            return method(request, metadata=self._metadata,
                          timeout=timeout if timeout is not None else self.timeout)
        except grpc.RpcError as e:
            raise errors.from_rpc_error(e) from None

    def _stream_to_result(self, call, progress: Optional[Callable[[Progress], None]],
                          result_field: str = "result"):
        """Reads a stream of progress events ending in a result; an exception
        (including KeyboardInterrupt) raised by `progress` cancels the call."""
        result = None
        try:
            for event in call:
                which = event.WhichOneof("event")
                if which == "progress":
                    if progress is not None:
                        progress(Progress.from_proto(event.progress))
                elif which == result_field:
                    result = getattr(event, result_field)
        except grpc.RpcError as e:
            raise errors.from_rpc_error(e) from None
        except BaseException:
            call.cancel()
            raise
        if result is None:
            raise errors.Internal("the call ended without a result", reason="NO_RESULT")
        return result

    def _open(self, info: DocumentInfo, live: bool,
              import_report: Optional[ImportReport] = None) -> Document:
        doc = Document(self, info, import_report)
        if live:
            doc.live()
        return doc

    def wait_ready(self, timeout: float = 10.0) -> None:
        """Waits until the connection is up (Unavailable after `timeout` seconds)."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout)
        except grpc.FutureTimeoutError:
            raise errors.Unavailable(f"no server at {self.address} after {timeout} s",
                                     reason="NOT_READY") from None

    def health(self) -> str:
        """The standard health service's answer: "SERVING", "NOT_SERVING", ..."""
        check = self._channel.unary_unary(
            "/grpc.health.v1.Health/Check",
            request_serializer=lambda _: b"",  # HealthCheckRequest{service: ""}
            response_deserializer=lambda data: data)
        data = self._call(check, None)
        # HealthCheckResponse: field 1 (status), a small varint.
        status = data[1] if len(data) >= 2 and data[0] == 0x08 else 0
        return _HEALTH[status] if status < len(_HEALTH) else str(status)

    # ------------------------------------------------------------ documents

    def documents(self) -> List[DocumentInfo]:
        """The documents the caller can see, ordered by id.

        Listing is cheap on the server: each DocumentInfo carries id, name,
        revision, node and link counts, mesh, owner and times; topology
        figures (components, branches, kinds) come from :meth:`Document.info`.
        """
        out: List[DocumentInfo] = []
        token = ""
        while True:
            req = documents_pb2.ListDocumentsRequest(page_size=1000, page_token=token)
            resp = self._call(self._documents.ListDocuments, req)
            out.extend(DocumentInfo.from_proto(d) for d in resp.documents)
            token = resp.next_page_token
            if not token:
                return out

    def open(self, document_id: str, live: bool = True) -> Document:
        """Opens a document by id (NotFound for an unknown one). With `live`
        the replica starts now and holds the current skeleton on return;
        otherwise it starts on the first read of nodes or links."""
        req = documents_pb2.GetDocumentRequest(id=str(document_id), view=documents_pb2.BASIC)
        resp = self._call(self._documents.GetDocument, req)
        return self._open(DocumentInfo.from_proto(resp.document), live)

    def create(self, name: str = "", nodes=None, links=None, next_id: Optional[int] = None,
               live: bool = True) -> Document:
        """Creates a document, empty or holding the given skeleton.

        Args:
            name: the document's name.
            nodes: Nodes, tuples (id, (x, y, z), radius[, articulation[, type[,
                tags[, locked]]]]) or mappings with those keys; or a dict
                id -> Node. A type is a number or a name ("soma"); tags are a
                list of str.
            links: pairs (a, b) of node ids.
            next_id: the first id new nodes get (default: above every id).
        """
        req = documents_pb2.CreateDocumentRequest(name=name)
        build_skeleton(nodes, links, next_id, req.skeleton)
        info = DocumentInfo.from_proto(self._call(self._documents.CreateDocument, req))
        return self._open(info, live)

    def import_file(self, path, format: Optional[str] = None, name: Optional[str] = None,
                    weld_tolerance: Optional[float] = None, live: bool = True) -> Document:
        """Imports a skeleton file as a new document, streaming it in chunks.

        `format` ("skel", "cg", "cgr", "cskel", "polylines", "swc", "obj",
        "json") defaults to detection from content and file name; `name`
        defaults to the file's; `weld_tolerance` (model units) joins close
        points of polyline formats. The import report is ``doc.import_report``.
        InvalidArgument with ``.line`` for a malformed file (nothing is created).
        """
        path = os.fspath(path)
        with open(path, "rb") as f:
            data = f.read()
        return self.import_bytes(data, os.path.basename(path), format=format, name=name,
                                 weld_tolerance=weld_tolerance, live=live)

    def import_bytes(self, data: bytes, file_name: str, format: Optional[str] = None,
                     name: Optional[str] = None, weld_tolerance: Optional[float] = None,
                     live: bool = True) -> Document:
        """Imports skeleton file contents (see :meth:`import_file`);
        `file_name` helps format detection and names the document."""
        header = documents_pb2.ImportHeader(file_name=file_name, size=len(data),
                                            format=format_value(format))
        if name:
            header.name = name
        if weld_tolerance is not None:
            header.weld_tolerance = float(weld_tolerance)

        def requests():
            yield documents_pb2.ImportDocumentRequest(header=header, chunk=data[:CHUNK_BYTES])
            for offset in range(CHUNK_BYTES, len(data), CHUNK_BYTES):
                yield documents_pb2.ImportDocumentRequest(chunk=data[offset:offset + CHUNK_BYTES])

        resp = self._call(self._documents.ImportDocument, requests())
        return self._open(DocumentInfo.from_proto(resp.document), live,
                          ImportReport.from_proto(resp.report))

    def from_swc(self, text, name: Optional[str] = None, live: bool = True) -> Document:
        """Creates a document from SWC text (a str, or bytes) through the
        server's SWC import: ids, types, positions, radii and parents, and
        the header comments, are kept (``doc.import_report`` lists what was
        repaired or dropped). `name` defaults to "untitled". InvalidArgument
        with ``.line`` for malformed text (nothing is created). The way there
        is :meth:`Document.to_swc`."""
        if isinstance(text, str):
            data = text.encode("utf-8")
        elif isinstance(text, (bytes, bytearray, memoryview)):
            data = bytes(text)
        else:
            raise bad_parameter(f"SWC text is a str or bytes, got {type(text).__name__}")
        name = name or "untitled"
        return self.import_bytes(data, f"{name}.swc", format="swc", name=name, live=live)

    def delete(self, document_id: str) -> None:
        """Deletes a document with its history (owner only: PermissionDenied)."""
        self._call(self._documents.DeleteDocument,
                   documents_pb2.DeleteDocumentRequest(id=str(document_id)))

    # ------------------------------------------------------------ meshes

    def upload_mesh(self, path) -> Mesh:
        """Uploads a mesh file (OFF, OBJ, PLY, STL), streamed in chunks; the
        id is the content hash (the same bytes give the same id)."""
        path = os.fspath(path)
        with open(path, "rb") as f:
            data = f.read()
        header = meshes_pb2.MeshHeader(file_name=os.path.basename(path), size=len(data))

        def requests():
            yield meshes_pb2.UploadMeshRequest(header=header, chunk=data[:CHUNK_BYTES])
            for offset in range(CHUNK_BYTES, len(data), CHUNK_BYTES):
                yield meshes_pb2.UploadMeshRequest(chunk=data[offset:offset + CHUNK_BYTES])

        return Mesh.from_proto(self._call(self._meshes.UploadMesh, requests()))

    def mesh(self, mesh_id: str) -> Mesh:
        """A stored mesh's description (NotFound)."""
        return Mesh.from_proto(
            self._call(self._meshes.GetMesh, meshes_pb2.GetMeshRequest(mesh=mesh_id)))

    def download_mesh(self, mesh=None, document=None) -> MeshData:
        """The vertex and face arrays of a mesh (by id or Mesh) or of a
        document's attached mesh."""
        req = meshes_pb2.GetMeshRequest()
        if mesh is not None:
            req.mesh = self._mesh_id(mesh, upload=False)
        if document is not None:
            req.document = document.id if isinstance(document, Document) else str(document)
        description, vertices, faces = None, [], []
        try:
            for chunk in self._meshes.DownloadMesh(req, metadata=self._metadata):
                if chunk.HasField("mesh") and description is None:
                    description = Mesh.from_proto(chunk.mesh)
                v, f = chunk.vertices, chunk.faces
                vertices.extend(zip(v[0::3], v[1::3], v[2::3]))
                faces.extend(zip(f[0::3], f[1::3], f[2::3]))
        except grpc.RpcError as e:
            raise errors.from_rpc_error(e) from None
        if description is None:
            raise errors.Internal("the mesh download carried no description", reason="NO_MESH")
        return MeshData(description, vertices, faces)

    def _mesh_id(self, mesh, upload: bool = True) -> str:
        if isinstance(mesh, Mesh):
            return mesh.id
        text = os.fspath(mesh)
        if upload and os.path.isfile(text):
            return self.upload_mesh(text).id
        return str(text)

    def extract(self, mesh, name: Optional[str] = None,
                progress: Optional[Callable[[Progress], None]] = None, live: bool = True,
                timeout: Optional[float] = None, **cgal_params) -> Document:
        """Extracts a skeleton from a mesh with CGAL's mean-curvature-flow
        skeletonization into a new document (radii from the surface, the
        mesh attached).

        Args:
            mesh: a mesh file path (uploaded first), a mesh id, or a Mesh.
            name: the new document's name (default: the mesh's).
            progress: called with each Progress; raise from it (or press
                Ctrl-C) to cancel, which creates nothing.
            cgal_params: max_triangle_angle (degrees, 110), min_edge_length
                (model units, 0.002 x bounding-box diagonal), max_iterations
                (500), area_variation_factor (0.0001), quality_speed_tradeoff
                (0.1), medially_centered_speed_tradeoff (0.2),
                is_medially_centered (True); unset = CGAL's default.
        """
        req = editing_pb2.ExtractSkeletonRequest(mesh=self._mesh_id(mesh), name=name or "")
        fields = req.params.DESCRIPTOR.fields_by_name
        for key, value in cgal_params.items():
            if key not in fields:
                raise bad_parameter(f"unknown extraction parameter {key!r}; one of "
                                    f"{', '.join(fields)}")
            if value is not None:
                try:
                    setattr(req.params, key, value)
                except (TypeError, ValueError) as e:
                    raise bad_parameter(f"extraction parameter {key}: {e}") from None
        call = self._edits.ExtractSkeleton(req, metadata=self._metadata, timeout=timeout)
        result = self._stream_to_result(call, progress)
        return self._open(DocumentInfo.from_proto(result.document), live,
                          ImportReport.from_proto(result.report))
