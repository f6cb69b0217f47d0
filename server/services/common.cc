#include <map>
#include <mutex>

#include "convert/convert.h"
#include "services/services.h"

namespace skeletonlab::server {

grpc::ServerUnaryReactor* RunUnary(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                                   const char* method, const std::string& document,
                                   const std::function<grpc::Status(const std::string&)>& body) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  std::string user;
  grpc::Status st = Guarded(method, user, document, [&]() -> grpc::Status {
    if (env.shutting_down && env.shutting_down->load())
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
    // A call whose deadline passed while it waited is not run at all.
    if (ctx->deadline() < std::chrono::system_clock::now())
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          "the call's deadline passed before it started; nothing was done");
    StatusOr<std::string> u = env.identity->UserOf(*ctx);
    if (!u.ok()) return ToGrpc(u.status());
    user = *u;
    return body(user);
  });
  reactor->Finish(st);
  return reactor;
}

Status CheckStreamedFileSize(const char* what, std::size_t header_bytes, std::size_t total_bytes,
                             std::size_t limit) {
  if (header_bytes <= limit && total_bytes <= limit) return Status::Ok();
  return Status::ResourceExhausted(std::string(what) + " is larger than the limit of " +
                                   std::to_string(limit) + " bytes")
      .WithReason("FILE_TOO_LARGE");
}

namespace {
std::mutex g_long_mu;
std::map<std::string, std::size_t> g_long_calls;
}  // namespace

StatusOr<std::unique_ptr<LongCallSlot>> LongCallSlot::Acquire(const std::string& user,
                                                              std::size_t limit) {
  std::lock_guard lock(g_long_mu);
  std::size_t& n = g_long_calls[user];
  if (n >= limit)
    return Status::ResourceExhausted(user + " already runs " + std::to_string(n) +
                                     " long operations; the limit is " + std::to_string(limit))
        .WithReason("TOO_MANY_LONG_CALLS");
  ++n;
  return std::unique_ptr<LongCallSlot>(new LongCallSlot(user));
}

LongCallSlot::~LongCallSlot() {
  std::lock_guard lock(g_long_mu);
  if (--g_long_calls[user_] == 0) g_long_calls.erase(user_);
}

}  // namespace skeletonlab::server
