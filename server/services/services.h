// The gRPC services. Each handler identifies the caller, finds the document
// through the registry (which decides access), calls the document or the core,
// converts, and finishes; every handler runs inside Guarded (call_context.h).
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <optional>

#include "call_context.h"
#include "registry.h"
#include "skeletonlab/v1/collaboration.grpc.pb.h"
#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/editing.grpc.pb.h"
#include "skeletonlab/v1/history.grpc.pb.h"
#include "skeletonlab/v1/meshes.grpc.pb.h"

namespace skeletonlab::server {

struct Limits {
  std::size_t max_import_bytes = 512u << 20;  // a file streamed to ImportDocument / UploadMesh
  std::size_t max_mesh_faces = 5'000'000;
  std::size_t max_watchers_per_document = 256;
  std::size_t max_long_calls_per_user = 2;
  std::size_t chunk_bytes = 1u << 20;  // export and download chunks
};

struct ServiceEnv {
  Registry* registry = nullptr;
  const Identity* identity = nullptr;
  Limits limits;
  std::atomic<bool>* shutting_down = nullptr;
};

std::unique_ptr<grpc::Service> MakeDocumentService(ServiceEnv* env);
std::unique_ptr<grpc::Service> MakeEditService(ServiceEnv* env);
std::unique_ptr<grpc::Service> MakeHistoryService(ServiceEnv* env);
std::unique_ptr<grpc::Service> MakeCollaborationService(ServiceEnv* env);
std::unique_ptr<grpc::Service> MakeMeshService(ServiceEnv* env);

// The revision a read request names: absent means the current one.
template <typename Request>
std::optional<std::uint64_t> RequestedRevision(const Request& req) {
  if (!req.has_revision()) return std::nullopt;
  return req.revision();
}

// RESOURCE_EXHAUSTED (FILE_TOO_LARGE) when a file streamed in chunks would
// pass `limit` bytes: `header_bytes` of its header message, `total_bytes`
// with the chunk just received. `what` names the file in the message.
Status CheckStreamedFileSize(const char* what, std::size_t header_bytes, std::size_t total_bytes,
                             std::size_t limit);

// Runs a unary handler: identifies the caller (UNAUTHENTICATED / INVALID_ARGUMENT
// when that fails), runs body(user) inside Guarded and finishes the reactor.
grpc::ServerUnaryReactor* RunUnary(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                                   const char* method, const std::string& document,
                                   const std::function<grpc::Status(const std::string& user)>& body);

// Per-user count of running long calls (extract, long batches), for the limit.
class LongCallSlot {
 public:
  // RESOURCE_EXHAUSTED when the user already runs `limit` long calls.
  static StatusOr<std::unique_ptr<LongCallSlot>> Acquire(const std::string& user,
                                                         std::size_t limit);
  ~LongCallSlot();

 private:
  explicit LongCallSlot(std::string user) : user_(std::move(user)) {}
  std::string user_;
};

}  // namespace skeletonlab::server
