// The gRPC services. Each handler identifies the caller, finds the document
// through the registry (which decides access), calls the document or the core,
// converts, and finishes; every handler runs inside Guarded (call_context.h).
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <future>
#include <memory>
#include <optional>

#include "call_context.h"
#include "forwarding.h"
#include "registry.h"
#include "work_pool.h"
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
  // CPU seconds one call may spend computing (0: no limit); past it the call
  // is refused with RESOURCE_EXHAUSTED (CPU_BUDGET) and commits nothing.
  double max_call_cpu_seconds = 300;
};

struct ServiceEnv {
  Registry* registry = nullptr;
  const Identity* identity = nullptr;
  Limits limits;
  std::atomic<bool>* shutting_down = nullptr;
  WorkPool* pool = nullptr;  // where handlers' work runs (work_pool.h)
  // A store shared with other instances: sends calls on to the instance that
  // holds their document (forwarding.h). Null otherwise.
  Forwarder* forwarder = nullptr;
};

// A unary call's request and response, for sending the call on to the
// instance that holds its document (a shared store): both null for calls that
// are always served here.
struct Forwardable {
  const google::protobuf::Message* request = nullptr;
  google::protobuf::Message* response = nullptr;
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

// Runs a unary handler on the work pool, never on gRPC's thread: identifies
// the caller (UNAUTHENTICATED / INVALID_ARGUMENT when that fails), runs
// body(user) inside Guarded and finishes the reactor. The body runs after the
// handler returned: it captures the request and response pointers by value.
// On a shared store, a call for a document held by another instance is sent
// on to it (`forward`) instead; one whose body found the lease lost meanwhile
// is sent on to the new holder.
grpc::ServerUnaryReactor* RunUnary(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                                   const char* method, const std::string& document,
                                   std::function<grpc::Status(const std::string& user)> body,
                                   Forwardable forward = {});

// The body of a call that changes a document: the caller, the document (access
// already checked) and the call's interruption check.
using DocumentBody = std::function<grpc::Status(
    const std::string& user, const std::shared_ptr<DocumentState>& doc, const LongCall& call)>;

// Runs a call that changes document `document` on that document's sequence:
// one at a time, in order, so that a call waiting for a busy document holds no
// thread. A `quick` call on an idle sequence runs at once on the calling
// thread (no hand-off). A call that lost its client, its deadline or the
// server while it was queued does nothing. Loading the document, when needed,
// happens on the pool. Forwarded like RunUnary.
grpc::ServerUnaryReactor* RunOnDocument(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                                        const char* method, const std::string& document,
                                        Access access, bool quick, DocumentBody body,
                                        Forwardable forward = {});

// The interruption check of a call (LongCall::check) running on the calling
// thread: CANCELLED once *client_gone (may be null), UNAVAILABLE once the
// server shuts down, DEADLINE_EXCEEDED past `deadline`, RESOURCE_EXHAUSTED
// (CPU_BUDGET) once the thread spent env.limits.max_call_cpu_seconds since the
// check was made.
std::function<Status()> CallCheck(const std::atomic<bool>* client_gone,
                                  std::chrono::system_clock::time_point deadline,
                                  const ServiceEnv& env);

// Runs fn() on the document's sequence and waits for its result: for threads
// of the server's own (streaming jobs), never gRPC's.
template <typename Fn>
auto RunOnSequenceAndWait(DocumentState& doc, Fn fn) -> decltype(fn()) {
  using Result = decltype(fn());
  std::promise<Result> done;
  std::future<Result> result = done.get_future();
  doc.sequence().Post([&] {
    try {
      done.set_value(fn());
    } catch (...) {
      done.set_exception(std::current_exception());
    }
  });
  return result.get();
}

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
