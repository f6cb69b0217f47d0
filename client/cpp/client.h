// Typed calls for every method of the SkeletonLab API (proto/skeletonlab/v1),
// plus the standard health check.
//
//   auto conn = Connection::Open(ConnectionOptions::FromEnvironment());
//   Client client(*conn);
//   Result<v1::ImportDocumentResponse> r = client.ImportFile("hand.skel", {});
//   if (!r.ok()) std::cerr << r.error().ToString();
//
// Every call takes CallOptions (deadline override, cancellation) and returns
// Result<T>: the reply, or the Error with the server's code and details (the
// codes each method returns are documented in the .proto files). Unary calls
// use the connection's `timeout`; file transfers and long operations (import,
// export, mesh upload and download, ApplyCommandsWithProgress, extraction) use
// `long_timeout`; Watch has no deadline.
//
// Files: ImportFile and UploadMeshFile stream the file in 1 MiB chunks and fail
// with INVALID_ARGUMENT (before any call) when it cannot be read.
//
// Thread-safety: a Client is thread-safe; calls may run concurrently.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "client/cpp/connection.h"
#include "client/cpp/result.h"
#include "skeletonlab/v1/collaboration.grpc.pb.h"
#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/editing.grpc.pb.h"
#include "skeletonlab/v1/history.grpc.pb.h"
#include "skeletonlab/v1/meshes.grpc.pb.h"

namespace skeletonlab::client {

namespace v1 = ::skeletonlab::v1;

// Progress of a long operation, as the server reports it.
using ProgressCallback = std::function<void(const v1::Progress&)>;
// Bytes moved so far and the total (0 when unknown), for file transfers.
using TransferCallback = std::function<void(std::uint64_t done, std::uint64_t total)>;

// grpc.health.v1 serving status.
enum class HealthStatus { kUnknown = 0, kServing = 1, kNotServing = 2, kServiceUnknown = 3 };
const char* HealthStatusName(HealthStatus s);  // "SERVING", ...

// An exported file: the report and the bytes.
struct ExportedFile {
  v1::ExportReport report;
  std::string data;
};

// A downloaded mesh: its description and arrays.
struct MeshData {
  v1::Mesh mesh;
  std::vector<float> vertices;       // x y z triples
  std::vector<std::uint32_t> faces;  // vertex index triples
};

// An open change feed. Read() blocks for the next event; it returns false when
// the stream ended, and Finish() then tells why (CANCELLED after Cancel()).
class WatchStream {
 public:
  ~WatchStream();
  bool Read(v1::WatchEvent* event);
  // Ends the stream from any thread; a blocked Read() returns false.
  void Cancel();
  // REQUIRES: Read() returned false.
  Result<void> Finish();

 private:
  friend class Client;
  WatchStream() = default;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<CancelScope> scope_;
  std::unique_ptr<grpc::ClientReader<v1::WatchEvent>> reader_;
};

class Client {
 public:
  explicit Client(std::shared_ptr<Connection> connection);

  const std::shared_ptr<Connection>& connection() const { return connection_; }

  // DocumentService.
  Result<v1::Document> CreateDocument(const v1::CreateDocumentRequest& request,
                                      const CallOptions& call = {});
  Result<v1::GetDocumentResponse> GetDocument(const v1::GetDocumentRequest& request,
                                              const CallOptions& call = {});
  Result<v1::ListDocumentsResponse> ListDocuments(const v1::ListDocumentsRequest& request,
                                                  const CallOptions& call = {});
  // Every page of ListDocuments.
  Result<std::vector<v1::Document>> ListAllDocuments(const CallOptions& call = {});
  Result<v1::Document> RenameDocument(const v1::RenameDocumentRequest& request,
                                      const CallOptions& call = {});
  Result<void> DeleteDocument(const v1::DeleteDocumentRequest& request,
                              const CallOptions& call = {});
  Result<v1::ShareDocumentResponse> ShareDocument(const v1::ShareDocumentRequest& request,
                                                  const CallOptions& call = {});
  // Streams `data` after `header` (header.size is set from data).
  Result<v1::ImportDocumentResponse> ImportDocument(v1::ImportHeader header, std::string_view data,
                                                    const TransferCallback& progress = {},
                                                    const CallOptions& call = {});
  // Streams the file at `path`; header.file_name defaults to the path's last
  // component.
  Result<v1::ImportDocumentResponse> ImportFile(const std::string& path, v1::ImportHeader header,
                                                const TransferCallback& progress = {},
                                                const CallOptions& call = {});
  Result<ExportedFile> ExportDocument(const v1::ExportDocumentRequest& request,
                                      const TransferCallback& progress = {},
                                      const CallOptions& call = {});
  // Opens the change feed (no deadline unless call.timeout is given).
  std::unique_ptr<WatchStream> Watch(const v1::WatchRequest& request, const CallOptions& call = {});

  // EditService.
  Result<v1::ApplyCommandsResponse> ApplyCommands(const v1::ApplyCommandsRequest& request,
                                                  const CallOptions& call = {});
  // The streaming form: progress events go to `progress`; cancelling the call
  // (call.cancel) commits nothing.
  Result<v1::ApplyCommandsResponse> ApplyCommandsWithProgress(
      const v1::ApplyCommandsRequest& request, const ProgressCallback& progress,
      const CallOptions& call = {});
  Result<v1::UndoResponse> Undo(const v1::UndoRequest& request, const CallOptions& call = {});
  Result<v1::UndoResponse> Redo(const v1::UndoRequest& request, const CallOptions& call = {});
  Result<v1::CheckReport> CheckDocument(const v1::CheckDocumentRequest& request,
                                        const CallOptions& call = {});
  Result<v1::ImportDocumentResponse> ExtractSkeleton(const v1::ExtractSkeletonRequest& request,
                                                     const ProgressCallback& progress,
                                                     const CallOptions& call = {});

  // HistoryService.
  Result<v1::ListRevisionsResponse> ListRevisions(const v1::ListRevisionsRequest& request,
                                                  const CallOptions& call = {});
  Result<v1::RestoreRevisionResponse> RestoreRevision(const v1::RestoreRevisionRequest& request,
                                                      const CallOptions& call = {});

  // CollaborationService.
  Result<v1::Selection> SetSelection(const v1::SetSelectionRequest& request,
                                     const CallOptions& call = {});
  Result<v1::Selection> UndoSelection(const v1::SelectionHistoryRequest& request,
                                      const CallOptions& call = {});
  Result<v1::Selection> RedoSelection(const v1::SelectionHistoryRequest& request,
                                      const CallOptions& call = {});
  Result<v1::Selection> GetSelection(const v1::SelectionHistoryRequest& request,
                                     const CallOptions& call = {});
  Result<v1::PresenceUpdate> ListPresence(const v1::ListPresenceRequest& request,
                                          const CallOptions& call = {});
  Result<v1::Comment> AddComment(const v1::AddCommentRequest& request,
                                 const CallOptions& call = {});
  Result<v1::Comment> EditComment(const v1::EditCommentRequest& request,
                                  const CallOptions& call = {});
  Result<v1::Comment> ResolveComment(const v1::ResolveCommentRequest& request,
                                     const CallOptions& call = {});
  Result<void> DeleteComment(const v1::DeleteCommentRequest& request, const CallOptions& call = {});
  Result<v1::ListCommentsResponse> ListComments(const v1::ListCommentsRequest& request,
                                                const CallOptions& call = {});
  // Review marks.
  Result<v1::ReviewStatus> MarkReviewed(const v1::ReviewRequest& request,
                                        const CallOptions& call = {});
  Result<v1::ReviewStatus> ClearReview(const v1::ReviewRequest& request,
                                       const CallOptions& call = {});
  Result<v1::ReviewStatus> GetReviewStatus(const v1::ReviewStatusRequest& request,
                                           const CallOptions& call = {});
  Result<v1::NextUnreviewedResponse> NextUnreviewed(const v1::NextUnreviewedRequest& request,
                                                    const CallOptions& call = {});

  // MeshService.
  Result<v1::Mesh> UploadMesh(v1::MeshHeader header, std::string_view data,
                              const TransferCallback& progress = {}, const CallOptions& call = {});
  Result<v1::Mesh> UploadMeshFile(const std::string& path, const TransferCallback& progress = {},
                                  const CallOptions& call = {});
  // The description UploadMeshFile would give, with nothing stored (the
  // server reads the file and forgets it).
  Result<v1::Mesh> DescribeMeshFile(const std::string& path,
                                    const TransferCallback& progress = {},
                                    const CallOptions& call = {});
  Result<v1::Mesh> GetMesh(const v1::GetMeshRequest& request, const CallOptions& call = {});
  Result<v1::Mesh> AttachMesh(const v1::AttachMeshRequest& request, const CallOptions& call = {});
  Result<MeshData> DownloadMesh(const v1::GetMeshRequest& request, const CallOptions& call = {});

  // grpc.health.v1.Health/Check for `service` ("" = the whole server).
  Result<HealthStatus> CheckHealth(const std::string& service = "", const CallOptions& call = {});

 private:
  Result<v1::Mesh> SendMeshFile(const std::string& path, bool describe_only,
                                const TransferCallback& progress, const CallOptions& call);

  std::shared_ptr<Connection> connection_;
  std::unique_ptr<v1::DocumentService::Stub> documents_;
  std::unique_ptr<v1::EditService::Stub> edits_;
  std::unique_ptr<v1::HistoryService::Stub> history_;
  std::unique_ptr<v1::CollaborationService::Stub> collaboration_;
  std::unique_ptr<v1::MeshService::Stub> meshes_;
};

}  // namespace skeletonlab::client
