#include "client/cpp/client.h"

#include <grpcpp/generic/generic_stub.h>

#include <fstream>
#include <future>

namespace skeletonlab::client {
namespace {

constexpr std::size_t kChunkBytes = 1u << 20;

Error Cancelled() { return Error::Make(grpc::StatusCode::CANCELLED, "cancelled"); }

// One unary call: metadata, deadline, cancellation, error decoding.
template <typename Resp, typename Req, typename Fn>
Result<Resp> Unary(const Connection& c, const CallOptions& call, const Req& request, Fn&& fn) {
  grpc::ClientContext ctx;
  c.Prepare(&ctx, c.options().timeout, call);
  CancelScope scope(call.cancel, &ctx);
  if (!scope.live()) return Cancelled();
  Resp resp;
  grpc::Status st = fn(&ctx, request, &resp);
  if (!st.ok()) return Error::FromStatus(st);
  return resp;
}

// Gives the next piece of an upload: true with a chunk, false at the end.
// Sets *error on failure.
using ChunkSource = std::function<bool(std::string* chunk, std::optional<Error>* error)>;

// A client-streaming upload: the first message carries the header.
template <typename Resp, typename Req, typename Open, typename SetHeader>
Result<Resp> Upload(const Connection& c, const CallOptions& call, Open&& open, SetHeader&& header,
                    const ChunkSource& source, std::uint64_t total,
                    const TransferCallback& progress) {
  grpc::ClientContext ctx;
  c.Prepare(&ctx, c.options().long_timeout, call);
  CancelScope scope(call.cancel, &ctx);
  if (!scope.live()) return Cancelled();
  Resp resp;
  std::unique_ptr<grpc::ClientWriter<Req>> writer = open(&ctx, &resp);
  Req msg;
  header(&msg);
  std::uint64_t sent = 0;
  std::optional<Error> read_error;
  bool sent_any = false;
  bool broken = false;
  for (;;) {
    std::string chunk;
    bool got = source(&chunk, &read_error);
    if (read_error) {
      ctx.TryCancel();
      break;
    }
    if (!got && sent_any) break;
    // The header goes with the first chunk (alone for an empty file).
    sent += chunk.size();
    msg.set_chunk(std::move(chunk));
    if (!writer->Write(msg)) {
      broken = true;  // the server ended the call; Finish says why
      break;
    }
    sent_any = true;
    if (progress) progress(sent, total);
    msg.Clear();
    if (!got) break;
  }
  if (!broken) writer->WritesDone();
  grpc::Status st = writer->Finish();
  if (read_error) return *read_error;
  if (!st.ok()) return Error::FromStatus(st);
  return resp;
}

ChunkSource BytesSource(std::string_view data) {
  auto offset = std::make_shared<std::size_t>(0);
  return [data, offset](std::string* chunk, std::optional<Error>*) {
    if (*offset >= data.size()) return false;
    std::size_t n = std::min(kChunkBytes, data.size() - *offset);
    chunk->assign(data.substr(*offset, n));
    *offset += n;
    return true;
  };
}

ChunkSource FileSource(std::shared_ptr<std::ifstream> in, std::string path) {
  return [in, path](std::string* chunk, std::optional<Error>* error) {
    chunk->resize(kChunkBytes);
    in->read(chunk->data(), static_cast<std::streamsize>(kChunkBytes));
    chunk->resize(static_cast<std::size_t>(in->gcount()));
    if (in->bad()) {
      *error = Error::Make(grpc::StatusCode::INVALID_ARGUMENT, "cannot read " + path);
      return false;
    }
    return !chunk->empty();
  };
}

struct OpenFile {
  std::shared_ptr<std::ifstream> stream;
  std::uint64_t size = 0;
};

Result<OpenFile> Open(const std::string& path) {
  auto in = std::make_shared<std::ifstream>(path, std::ios::binary | std::ios::ate);
  if (!*in)
    return Error::Make(grpc::StatusCode::INVALID_ARGUMENT,
                       "cannot open " + path + ": no such file or not readable");
  std::streamoff size = in->tellg();
  in->seekg(0);
  if (size < 0 || !*in)
    return Error::Make(grpc::StatusCode::INVALID_ARGUMENT, path + " is not a regular file");
  return OpenFile{in, static_cast<std::uint64_t>(size)};
}

std::string BaseName(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// A server stream of progress events ending in a result.
template <typename Result_, typename Event, typename Fn, typename Take>
Result<Result_> ProgressStream(const Connection& c, const CallOptions& call, Fn&& open,
                               Take&& take, const ProgressCallback& progress) {
  grpc::ClientContext ctx;
  c.Prepare(&ctx, c.options().long_timeout, call);
  CancelScope scope(call.cancel, &ctx);
  if (!scope.live()) return Cancelled();
  std::unique_ptr<grpc::ClientReader<Event>> reader = open(&ctx);
  Event e;
  std::optional<Result_> result;
  while (reader->Read(&e)) {
    if (e.has_progress()) {
      if (progress) progress(e.progress());
    } else if (auto r = take(&e)) {
      result = std::move(*r);
    }
  }
  grpc::Status st = reader->Finish();
  if (!st.ok()) return Error::FromStatus(st);
  if (!result)
    return Error::Make(grpc::StatusCode::INTERNAL, "the server ended the stream without a result");
  return std::move(*result);
}

}  // namespace

const char* HealthStatusName(HealthStatus s) {
  switch (s) {
    case HealthStatus::kServing: return "SERVING";
    case HealthStatus::kNotServing: return "NOT_SERVING";
    case HealthStatus::kServiceUnknown: return "SERVICE_UNKNOWN";
    default: return "UNKNOWN";
  }
}

WatchStream::~WatchStream() {
  if (reader_) {
    // A stream dropped before its end is cancelled, then drained.
    context_->TryCancel();
    v1::WatchEvent e;
    while (reader_->Read(&e)) {
    }
    reader_->Finish().ok();
  }
}

bool WatchStream::Read(v1::WatchEvent* event) { return reader_ && reader_->Read(event); }

void WatchStream::Cancel() { context_->TryCancel(); }

Result<void> WatchStream::Finish() {
  if (!reader_) return Cancelled();
  grpc::Status st = reader_->Finish();
  reader_.reset();
  if (!st.ok()) return Error::FromStatus(st);
  return {};
}

Client::Client(std::shared_ptr<Connection> connection)
    : connection_(std::move(connection)),
      documents_(v1::DocumentService::NewStub(connection_->channel())),
      edits_(v1::EditService::NewStub(connection_->channel())),
      history_(v1::HistoryService::NewStub(connection_->channel())),
      collaboration_(v1::CollaborationService::NewStub(connection_->channel())),
      meshes_(v1::MeshService::NewStub(connection_->channel())) {}

// DocumentService.

Result<v1::Document> Client::CreateDocument(const v1::CreateDocumentRequest& request,
                                            const CallOptions& call) {
  return Unary<v1::Document>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return documents_->CreateDocument(ctx, req, resp);
  });
}

Result<v1::GetDocumentResponse> Client::GetDocument(const v1::GetDocumentRequest& request,
                                                    const CallOptions& call) {
  return Unary<v1::GetDocumentResponse>(*connection_, call, request,
                                        [&](auto* ctx, auto& req, auto* resp) {
                                          return documents_->GetDocument(ctx, req, resp);
                                        });
}

Result<v1::ListDocumentsResponse> Client::ListDocuments(const v1::ListDocumentsRequest& request,
                                                        const CallOptions& call) {
  return Unary<v1::ListDocumentsResponse>(*connection_, call, request,
                                          [&](auto* ctx, auto& req, auto* resp) {
                                            return documents_->ListDocuments(ctx, req, resp);
                                          });
}

Result<std::vector<v1::Document>> Client::ListAllDocuments(const CallOptions& call) {
  std::vector<v1::Document> out;
  v1::ListDocumentsRequest req;
  req.set_page_size(1000);
  for (;;) {
    Result<v1::ListDocumentsResponse> page = ListDocuments(req, call);
    if (!page.ok()) return page.error();
    for (v1::Document& d : *page->mutable_documents()) out.push_back(std::move(d));
    if (page->next_page_token().empty()) break;
    req.set_page_token(page->next_page_token());
  }
  return out;
}

Result<v1::Document> Client::RenameDocument(const v1::RenameDocumentRequest& request,
                                            const CallOptions& call) {
  return Unary<v1::Document>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return documents_->RenameDocument(ctx, req, resp);
  });
}

Result<void> Client::DeleteDocument(const v1::DeleteDocumentRequest& request,
                                    const CallOptions& call) {
  auto r = Unary<v1::DeleteDocumentResponse>(*connection_, call, request,
                                             [&](auto* ctx, auto& req, auto* resp) {
                                               return documents_->DeleteDocument(ctx, req, resp);
                                             });
  if (!r.ok()) return r.error();
  return {};
}

Result<v1::ShareDocumentResponse> Client::ShareDocument(const v1::ShareDocumentRequest& request,
                                                        const CallOptions& call) {
  return Unary<v1::ShareDocumentResponse>(*connection_, call, request,
                                          [&](auto* ctx, auto& req, auto* resp) {
                                            return documents_->ShareDocument(ctx, req, resp);
                                          });
}

Result<v1::ImportDocumentResponse> Client::ImportDocument(v1::ImportHeader header,
                                                          std::string_view data,
                                                          const TransferCallback& progress,
                                                          const CallOptions& call) {
  header.set_size(data.size());
  return Upload<v1::ImportDocumentResponse, v1::ImportDocumentRequest>(
      *connection_, call,
      [&](grpc::ClientContext* ctx, v1::ImportDocumentResponse* resp) {
        return documents_->ImportDocument(ctx, resp);
      },
      [&](v1::ImportDocumentRequest* m) { *m->mutable_header() = header; }, BytesSource(data),
      data.size(), progress);
}

Result<v1::ImportDocumentResponse> Client::ImportFile(const std::string& path,
                                                      v1::ImportHeader header,
                                                      const TransferCallback& progress,
                                                      const CallOptions& call) {
  Result<OpenFile> f = Open(path);
  if (!f.ok()) return f.error();
  if (header.file_name().empty()) header.set_file_name(BaseName(path));
  header.set_size(f->size);
  return Upload<v1::ImportDocumentResponse, v1::ImportDocumentRequest>(
      *connection_, call,
      [&](grpc::ClientContext* ctx, v1::ImportDocumentResponse* resp) {
        return documents_->ImportDocument(ctx, resp);
      },
      [&](v1::ImportDocumentRequest* m) { *m->mutable_header() = header; },
      FileSource(f->stream, path), f->size, progress);
}

Result<ExportedFile> Client::ExportDocument(const v1::ExportDocumentRequest& request,
                                            const TransferCallback& progress,
                                            const CallOptions& call) {
  grpc::ClientContext ctx;
  connection_->Prepare(&ctx, connection_->options().long_timeout, call);
  CancelScope scope(call.cancel, &ctx);
  if (!scope.live()) return Cancelled();
  std::unique_ptr<grpc::ClientReader<v1::ExportDocumentResponse>> reader =
      documents_->ExportDocument(&ctx, request);
  ExportedFile out;
  v1::ExportDocumentResponse msg;
  bool first = true;
  while (reader->Read(&msg)) {
    if (first && msg.has_report()) {
      out.report = msg.report();
      out.data.reserve(out.report.size());
    }
    first = false;
    out.data.append(msg.chunk());
    if (progress) progress(out.data.size(), out.report.size());
  }
  grpc::Status st = reader->Finish();
  if (!st.ok()) return Error::FromStatus(st);
  return out;
}

std::unique_ptr<WatchStream> Client::Watch(const v1::WatchRequest& request,
                                           const CallOptions& call) {
  std::unique_ptr<WatchStream> w(new WatchStream());
  w->context_ = std::make_unique<grpc::ClientContext>();
  connection_->Prepare(w->context_.get(), std::chrono::milliseconds(0), call);
  w->scope_ = std::make_unique<CancelScope>(call.cancel, w->context_.get());
  w->reader_ = documents_->Watch(w->context_.get(), request);
  return w;
}

// EditService.

Result<v1::ApplyCommandsResponse> Client::ApplyCommands(const v1::ApplyCommandsRequest& request,
                                                        const CallOptions& call) {
  return Unary<v1::ApplyCommandsResponse>(*connection_, call, request,
                                          [&](auto* ctx, auto& req, auto* resp) {
                                            return edits_->ApplyCommands(ctx, req, resp);
                                          });
}

Result<v1::ApplyCommandsResponse> Client::ApplyCommandsWithProgress(
    const v1::ApplyCommandsRequest& request, const ProgressCallback& progress,
    const CallOptions& call) {
  return ProgressStream<v1::ApplyCommandsResponse, v1::ApplyCommandsEvent>(
      *connection_, call,
      [&](grpc::ClientContext* ctx) { return edits_->ApplyCommandsWithProgress(ctx, request); },
      [](v1::ApplyCommandsEvent* e) -> std::optional<v1::ApplyCommandsResponse> {
        if (!e->has_result()) return std::nullopt;
        return std::move(*e->mutable_result());
      },
      progress);
}

Result<v1::UndoResponse> Client::Undo(const v1::UndoRequest& request, const CallOptions& call) {
  return Unary<v1::UndoResponse>(*connection_, call, request,
                                 [&](auto* ctx, auto& req, auto* resp) {
                                   return edits_->Undo(ctx, req, resp);
                                 });
}

Result<v1::UndoResponse> Client::Redo(const v1::UndoRequest& request, const CallOptions& call) {
  return Unary<v1::UndoResponse>(*connection_, call, request,
                                 [&](auto* ctx, auto& req, auto* resp) {
                                   return edits_->Redo(ctx, req, resp);
                                 });
}

Result<v1::CheckReport> Client::CheckDocument(const v1::CheckDocumentRequest& request,
                                              const CallOptions& call) {
  return Unary<v1::CheckReport>(*connection_, call, request,
                                [&](auto* ctx, auto& req, auto* resp) {
                                  return edits_->CheckDocument(ctx, req, resp);
                                });
}

Result<v1::ImportDocumentResponse> Client::ExtractSkeleton(
    const v1::ExtractSkeletonRequest& request, const ProgressCallback& progress,
    const CallOptions& call) {
  return ProgressStream<v1::ImportDocumentResponse, v1::ExtractSkeletonEvent>(
      *connection_, call,
      [&](grpc::ClientContext* ctx) { return edits_->ExtractSkeleton(ctx, request); },
      [](v1::ExtractSkeletonEvent* e) -> std::optional<v1::ImportDocumentResponse> {
        if (!e->has_result()) return std::nullopt;
        return std::move(*e->mutable_result());
      },
      progress);
}

// HistoryService.

Result<v1::ListRevisionsResponse> Client::ListRevisions(const v1::ListRevisionsRequest& request,
                                                        const CallOptions& call) {
  return Unary<v1::ListRevisionsResponse>(*connection_, call, request,
                                          [&](auto* ctx, auto& req, auto* resp) {
                                            return history_->ListRevisions(ctx, req, resp);
                                          });
}

Result<v1::RestoreRevisionResponse> Client::RestoreRevision(
    const v1::RestoreRevisionRequest& request, const CallOptions& call) {
  return Unary<v1::RestoreRevisionResponse>(*connection_, call, request,
                                            [&](auto* ctx, auto& req, auto* resp) {
                                              return history_->RestoreRevision(ctx, req, resp);
                                            });
}

// CollaborationService.

Result<v1::Selection> Client::SetSelection(const v1::SetSelectionRequest& request,
                                           const CallOptions& call) {
  return Unary<v1::Selection>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->SetSelection(ctx, req, resp);
  });
}

Result<v1::Selection> Client::UndoSelection(const v1::SelectionHistoryRequest& request,
                                            const CallOptions& call) {
  return Unary<v1::Selection>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->UndoSelection(ctx, req, resp);
  });
}

Result<v1::Selection> Client::RedoSelection(const v1::SelectionHistoryRequest& request,
                                            const CallOptions& call) {
  return Unary<v1::Selection>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->RedoSelection(ctx, req, resp);
  });
}

Result<v1::Selection> Client::GetSelection(const v1::SelectionHistoryRequest& request,
                                           const CallOptions& call) {
  return Unary<v1::Selection>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->GetSelection(ctx, req, resp);
  });
}

Result<v1::PresenceUpdate> Client::ListPresence(const v1::ListPresenceRequest& request,
                                                const CallOptions& call) {
  return Unary<v1::PresenceUpdate>(*connection_, call, request,
                                   [&](auto* ctx, auto& req, auto* resp) {
                                     return collaboration_->ListPresence(ctx, req, resp);
                                   });
}

Result<v1::Comment> Client::AddComment(const v1::AddCommentRequest& request,
                                       const CallOptions& call) {
  return Unary<v1::Comment>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->AddComment(ctx, req, resp);
  });
}

Result<v1::Comment> Client::EditComment(const v1::EditCommentRequest& request,
                                        const CallOptions& call) {
  return Unary<v1::Comment>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->EditComment(ctx, req, resp);
  });
}

Result<v1::Comment> Client::ResolveComment(const v1::ResolveCommentRequest& request,
                                           const CallOptions& call) {
  return Unary<v1::Comment>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->ResolveComment(ctx, req, resp);
  });
}

Result<void> Client::DeleteComment(const v1::DeleteCommentRequest& request,
                                   const CallOptions& call) {
  auto r = Unary<v1::DeleteCommentResponse>(*connection_, call, request,
                                            [&](auto* ctx, auto& req, auto* resp) {
                                              return collaboration_->DeleteComment(ctx, req, resp);
                                            });
  if (!r.ok()) return r.error();
  return {};
}

Result<v1::ListCommentsResponse> Client::ListComments(const v1::ListCommentsRequest& request,
                                                      const CallOptions& call) {
  return Unary<v1::ListCommentsResponse>(*connection_, call, request,
                                         [&](auto* ctx, auto& req, auto* resp) {
                                           return collaboration_->ListComments(ctx, req, resp);
                                         });
}

Result<v1::ReviewStatus> Client::MarkReviewed(const v1::ReviewRequest& request, const CallOptions& call) {
  return Unary<v1::ReviewStatus>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->MarkReviewed(ctx, req, resp);
  });
}

Result<v1::ReviewStatus> Client::ClearReview(const v1::ReviewRequest& request, const CallOptions& call) {
  return Unary<v1::ReviewStatus>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->ClearReview(ctx, req, resp);
  });
}

Result<v1::ReviewStatus> Client::GetReviewStatus(const v1::ReviewStatusRequest& request, const CallOptions& call) {
  return Unary<v1::ReviewStatus>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->GetReviewStatus(ctx, req, resp);
  });
}

Result<v1::NextUnreviewedResponse> Client::NextUnreviewed(const v1::NextUnreviewedRequest& request, const CallOptions& call) {
  return Unary<v1::NextUnreviewedResponse>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return collaboration_->NextUnreviewed(ctx, req, resp);
  });
}

// MeshService.

Result<v1::Mesh> Client::UploadMesh(v1::MeshHeader header, std::string_view data,
                                    const TransferCallback& progress, const CallOptions& call) {
  header.set_size(data.size());
  return Upload<v1::Mesh, v1::UploadMeshRequest>(
      *connection_, call,
      [&](grpc::ClientContext* ctx, v1::Mesh* resp) { return meshes_->UploadMesh(ctx, resp); },
      [&](v1::UploadMeshRequest* m) { *m->mutable_header() = header; }, BytesSource(data),
      data.size(), progress);
}

Result<v1::Mesh> Client::UploadMeshFile(const std::string& path, const TransferCallback& progress,
                                        const CallOptions& call) {
  return SendMeshFile(path, /*describe_only=*/false, progress, call);
}

Result<v1::Mesh> Client::DescribeMeshFile(const std::string& path,
                                          const TransferCallback& progress,
                                          const CallOptions& call) {
  return SendMeshFile(path, /*describe_only=*/true, progress, call);
}

Result<v1::Mesh> Client::SendMeshFile(const std::string& path, bool describe_only,
                                      const TransferCallback& progress, const CallOptions& call) {
  Result<OpenFile> f = Open(path);
  if (!f.ok()) return f.error();
  v1::MeshHeader header;
  header.set_file_name(BaseName(path));
  header.set_size(f->size);
  header.set_describe_only(describe_only);
  return Upload<v1::Mesh, v1::UploadMeshRequest>(
      *connection_, call,
      [&](grpc::ClientContext* ctx, v1::Mesh* resp) { return meshes_->UploadMesh(ctx, resp); },
      [&](v1::UploadMeshRequest* m) { *m->mutable_header() = header; },
      FileSource(f->stream, path), f->size, progress);
}

Result<v1::Mesh> Client::GetMesh(const v1::GetMeshRequest& request, const CallOptions& call) {
  return Unary<v1::Mesh>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return meshes_->GetMesh(ctx, req, resp);
  });
}

Result<v1::Mesh> Client::AttachMesh(const v1::AttachMeshRequest& request,
                                    const CallOptions& call) {
  return Unary<v1::Mesh>(*connection_, call, request, [&](auto* ctx, auto& req, auto* resp) {
    return meshes_->AttachMesh(ctx, req, resp);
  });
}

Result<MeshData> Client::DownloadMesh(const v1::GetMeshRequest& request,
                                      const CallOptions& call) {
  grpc::ClientContext ctx;
  connection_->Prepare(&ctx, connection_->options().long_timeout, call);
  CancelScope scope(call.cancel, &ctx);
  if (!scope.live()) return Cancelled();
  std::unique_ptr<grpc::ClientReader<v1::MeshChunk>> reader = meshes_->DownloadMesh(&ctx, request);
  MeshData out;
  v1::MeshChunk chunk;
  while (reader->Read(&chunk)) {
    if (chunk.has_mesh()) out.mesh = chunk.mesh();
    out.vertices.insert(out.vertices.end(), chunk.vertices().begin(), chunk.vertices().end());
    out.faces.insert(out.faces.end(), chunk.faces().begin(), chunk.faces().end());
  }
  grpc::Status st = reader->Finish();
  if (!st.ok()) return Error::FromStatus(st);
  return out;
}

// Health: grpc.health.v1.Health/Check through the generic stub. The request
// is HealthCheckRequest{string service = 1}; the reply
// HealthCheckResponse{ServingStatus status = 1}.
Result<HealthStatus> Client::CheckHealth(const std::string& service, const CallOptions& call) {
  std::string request;
  if (!service.empty()) {
    request.push_back(0x0a);
    std::size_t n = service.size();
    while (n >= 0x80) {
      request.push_back(static_cast<char>((n & 0x7f) | 0x80));
      n >>= 7;
    }
    request.push_back(static_cast<char>(n));
    request += service;
  }
  grpc::Slice slice(request);
  grpc::ByteBuffer req_buf(&slice, 1);
  grpc::ByteBuffer resp_buf;
  grpc::ClientContext ctx;
  connection_->Prepare(&ctx, connection_->options().timeout, call);
  CancelScope scope(call.cancel, &ctx);
  if (!scope.live()) return Cancelled();
  grpc::GenericStub stub(connection_->channel());
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &req_buf, &resp_buf,
                 [&done](grpc::Status st) { done.set_value(std::move(st)); });
  grpc::Status st = done.get_future().get();
  if (!st.ok()) return Error::FromStatus(st);
  std::vector<grpc::Slice> slices;
  if (!resp_buf.Dump(&slices).ok())
    return Error::Make(grpc::StatusCode::INTERNAL, "unreadable health reply");
  std::string bytes;
  for (const grpc::Slice& s : slices)
    bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  // Field 1, varint; an empty reply is status 0 (UNKNOWN).
  std::uint64_t status = 0;
  std::size_t i = 0;
  while (i < bytes.size()) {
    std::uint64_t key = 0;
    int shift = 0;
    while (i < bytes.size()) {
      unsigned char b = static_cast<unsigned char>(bytes[i++]);
      key |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      shift += 7;
      if (!(b & 0x80)) break;
    }
    if (key != 0x08) break;  // only field 1 (varint) is defined
    std::uint64_t v = 0;
    shift = 0;
    while (i < bytes.size()) {
      unsigned char b = static_cast<unsigned char>(bytes[i++]);
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      shift += 7;
      if (!(b & 0x80)) break;
    }
    status = v;
  }
  if (status > 3) status = 0;
  return static_cast<HealthStatus>(status);
}

}  // namespace skeletonlab::client
