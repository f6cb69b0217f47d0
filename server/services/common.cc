#include <time.h>

#include <map>
#include <mutex>

#include "convert/convert.h"
#include "skeletonlab/v1/errors.pb.h"
#include "services/services.h"

namespace skeletonlab::server {

namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Identifies the caller and refuses calls that must not start.
grpc::Status Admit(grpc::CallbackServerContext* ctx, const ServiceEnv& env, std::string* user) {
  if (env.shutting_down && env.shutting_down->load())
    return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
  // A call whose deadline passed while it waited is not run at all.
  if (ctx->deadline() < std::chrono::system_clock::now())
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "the call's deadline passed before it started; nothing was done");
  StatusOr<std::string> u = env.identity->UserOf(*ctx);
  if (!u.ok()) return ToGrpc(u.status());
  *user = *u;
  return grpc::Status::OK;
}

// A shared store: sends the call on to the instance that holds `document`
// when that is another one, and finishes `reactor` with its answer. False when
// the call is served here: no shared store, no document or nothing to forward
// with, a caller who is not admitted (refused here), the document held here
// or taken here now, a store error (the body meets it too), or a call
// forwarded too often already.
bool SendOn(grpc::CallbackServerContext* ctx, const ServiceEnv& env, const char* method,
            const std::string& document, const Forwardable& forward,
            grpc::ServerUnaryReactor* reactor) {
  if (env.forwarder == nullptr || document.empty() || forward.request == nullptr ||
      Hops(*ctx) >= kMaxHops)
    return false;
  StatusOr<std::string> user = env.identity->UserOf(*ctx);
  if (!user.ok()) return false;
  StatusOr<Placement> where = env.registry->Place(document);
  if (!where.ok() || where->local) return false;
  auto start = std::chrono::steady_clock::now();
  std::string address = where->address;
  env.forwarder->Unary(*ctx, address, MethodPath(method), *forward.request, forward.response,
                       [reactor, method, document, address, start, u = *user](grpc::Status st) {
                         Log(LogLevel::kInfo, "forwarded",
                             {{"method", method},
                              {"user", u},
                              {"document", document},
                              {"to", address},
                              {"code", std::string(StatusCodeName(
                                           static_cast<StatusCode>(st.error_code())))},
                              {"ms", std::to_string(std::chrono::duration<double, std::milli>(
                                                        std::chrono::steady_clock::now() - start)
                                                        .count())}});
                         reactor->Finish(st);
                       });
  return true;
}

// Whether a refusal carries `reason` (its ErrorInfo, convert.cc's ToGrpc).
bool HasReason(const grpc::Status& st, const char* reason) {
  v1::RpcStatus rpc;
  if (st.error_details().empty() || !rpc.ParseFromString(st.error_details())) return false;
  for (const google::protobuf::Any& any : rpc.details()) {
    v1::SkeletonErrorDetail detail;
    if (any.UnpackTo(&detail) && detail.reason() == reason) return true;
  }
  return false;
}

// After a call failed because its document's lease was lost meanwhile (a
// write was fenced: LEASE_LOST, nothing written), the call is sent on to the
// new holder.
bool SendOnAfterLostLease(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                          const char* method, const std::string& document,
                          const Forwardable& forward, grpc::ServerUnaryReactor* reactor,
                          const grpc::Status& st) {
  if (st.ok() || env.forwarder == nullptr || document.empty() ||
      !HasReason(st, "LEASE_LOST") || !env.registry->LeaseLost(document))
    return false;
  return SendOn(ctx, env, method, document, forward, reactor);
}

}  // namespace

std::function<Status()> CallCheck(const std::atomic<bool>* client_gone,
                                  std::chrono::system_clock::time_point deadline,
                                  const ServiceEnv& env) {
  const double start = ThreadCpuSeconds();
  const auto wall_start = std::chrono::steady_clock::now();
  const double budget = env.limits.max_call_cpu_seconds;
  std::atomic<bool>* shutting_down = env.shutting_down;
  return [client_gone, deadline, start, wall_start, budget, shutting_down]() -> Status {
    if (client_gone && client_gone->load(std::memory_order_relaxed))
      return Status::Cancelled("the client cancelled the call").WithReason("CANCELLED");
    if (shutting_down && shutting_down->load(std::memory_order_relaxed))
      return Status::Unavailable("the server is shutting down").WithReason("SHUTTING_DOWN");
    if (std::chrono::system_clock::now() > deadline)
      return Status(StatusCode::kDeadlineExceeded, "the call's deadline passed")
          .WithReason("DEADLINE_EXCEEDED");
    // The CPU clock is a system call; a thread's CPU time never runs ahead of
    // the wall clock, so it is read only once the call has run for its budget.
    if (budget > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() >
            budget &&
        ThreadCpuSeconds() - start > budget) {
      char text[64];
      std::snprintf(text, sizeof text, "%g", budget);
      return Status::ResourceExhausted(std::string("the call used its CPU budget of ") + text +
                                       " s; ask for less work (fewer nodes, iterations or a "
                                       "smaller factor)")
          .WithReason("CPU_BUDGET");
    }
    return Status::Ok();
  };
}

grpc::ServerUnaryReactor* RunUnary(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                                   const char* method, const std::string& document,
                                   std::function<grpc::Status(const std::string& user)> body,
                                   Forwardable forward) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  // The body runs on the pool: a read may convert a large document or read
  // the store, and gRPC's threads must stay free for everyone else.
  env.pool->Post([ctx, &env, method, document, body = std::move(body), reactor, forward] {
    // (No registry lookup at all when the store is not shared.)
    if (env.forwarder != nullptr && !env.registry->IsLoaded(document) &&
        SendOn(ctx, env, method, document, forward, reactor))
      return;
    std::string user;
    grpc::Status st = Guarded(method, user, document, [&]() -> grpc::Status {
      grpc::Status admitted = Admit(ctx, env, &user);
      if (!admitted.ok()) return admitted;
      return body(user);
    });
    if (SendOnAfterLostLease(ctx, env, method, document, forward, reactor, st)) return;
    reactor->Finish(st);
  });
  return reactor;
}

grpc::ServerUnaryReactor* RunOnDocument(grpc::CallbackServerContext* ctx, const ServiceEnv& env,
                                        const char* method, const std::string& document,
                                        Access access, bool quick, DocumentBody body,
                                        Forwardable forward) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  struct Call {
    grpc::CallbackServerContext* ctx;
    const ServiceEnv* env;
    const char* method;
    std::string document;
    Access access;
    DocumentBody body;
    Forwardable forward;
    grpc::ServerUnaryReactor* reactor;
    std::string user;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

    void Finish(const grpc::Status& st) {
      LogCall(method, user, document, st, start);
      reactor->Finish(st);
    }
    // Runs the body on the document's sequence (the calling thread is the
    // sequence's, or the pool's while it is not yet known).
    void Run(const std::shared_ptr<DocumentState>& doc) {
      grpc::Status st = Guarded(method, user, document, [&]() -> grpc::Status {
        // Queued behind a long operation, the call may have lost its client,
        // its deadline or the server meanwhile.
        LongCall call;
        call.check = CallCheck(nullptr, ctx->deadline(), *env);
        if (ctx->IsCancelled())
          return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled; nothing was done");
        if (Status stop = call.check(); !stop.ok())
          return ToGrpc(Status(stop.code(), stop.message() + "; nothing was done")
                            .WithReason(stop.reason()));
        // The client's cancellation, seen from any thread.
        auto* context = ctx;
        call.check = [context, inner = call.check]() -> Status {
          if (context->IsCancelled())
            return Status::Cancelled("the client cancelled the call").WithReason("CANCELLED");
          return inner();
        };
        return body(user, doc, call);
      });
      if (SendOnAfterLostLease(ctx, *env, method, document, forward, reactor, st)) return;
      reactor->Finish(st);
    }
  };
  auto call = std::make_shared<Call>();
  call->ctx = ctx;
  call->env = &env;
  call->method = method;
  call->document = document;
  call->access = access;
  call->body = std::move(body);
  call->forward = forward;
  call->reactor = reactor;

  grpc::Status admitted = Admit(ctx, env, &call->user);
  if (!admitted.ok()) {
    call->Finish(admitted);
    return reactor;
  }
  auto queue = [call](const std::shared_ptr<DocumentState>& doc) {
    doc->sequence().Post([call, doc] { call->Run(doc); });
  };
  if (env.registry->IsLoaded(document)) {
    StatusOr<std::shared_ptr<DocumentState>> doc =
        env.registry->Get(document, call->user, access);
    if (!doc.ok()) {
      call->Finish(ToGrpc(doc.status()));
      return reactor;
    }
    std::shared_ptr<DocumentState> d = *doc;
    if (quick && d->sequence().TryRunInline([&] { call->Run(d); })) return reactor;
    queue(d);
    return reactor;
  }
  // Loading reads the store: on the pool, then the document's sequence.
  env.pool->Post([call, queue] {
    if (SendOn(call->ctx, *call->env, call->method, call->document, call->forward,
               call->reactor))
      return;
    StatusOr<std::shared_ptr<DocumentState>> doc =
        call->env->registry->Get(call->document, call->user, call->access);
    if (!doc.ok()) {
      call->Finish(ToGrpc(doc.status()));
      return;
    }
    queue(*doc);
  });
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
