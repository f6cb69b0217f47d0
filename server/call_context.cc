#include "call_context.h"

namespace skeletonlab::server {

bool ValidUserName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '.' || c == '_' || c == '-' || c == '@';
    if (!ok) return false;
  }
  return true;
}

StatusOr<std::string> LocalIdentity::UserOf(const grpc::ServerContextBase& context) const {
  const auto& md = context.client_metadata();
  auto it = md.find("x-skeletonlab-user");
  if (it == md.end()) return std::string("local");
  std::string name(it->second.data(), it->second.size());
  if (!ValidUserName(name))
    return Status::InvalidArgument("bad user name in x-skeletonlab-user: use 1-64 of A-Z a-z 0-9 . _ @ -");
  return name;
}

StatusOr<std::unique_ptr<CredentialWatch>> LocalIdentity::WatchCredentials(
    const grpc::ServerContextBase&, const std::string&, std::function<void()>) const {
  return std::make_unique<CredentialWatch>();
}

Status CredentialsRevoked() {
  return Status(StatusCode::kUnauthenticated,
                "the credentials of this call were revoked while it ran (the user was removed "
                "from the server's auth file or given a new token)")
      .WithReason("CREDENTIALS_REVOKED");
}

StatusOr<std::unique_ptr<StreamCredentials>> StreamCredentials::Watch(
    const Identity& identity, const grpc::ServerContextBase& context, const std::string& user,
    std::function<void()> on_revoke) {
  auto revoked = std::make_shared<std::atomic<bool>>(false);
  SKL_ASSIGN_OR_RETURN(
      std::unique_ptr<CredentialWatch> watch,
      identity.WatchCredentials(context, user, [revoked, on_revoke = std::move(on_revoke)] {
        revoked->store(true);
        if (on_revoke) on_revoke();
      }));
  std::unique_ptr<StreamCredentials> out(new StreamCredentials(std::move(revoked)));
  out->watch_ = std::move(watch);
  return out;
}

grpc::Status Guarded(const char* method, const std::string& user, const std::string& document,
                     const std::function<grpc::Status()>& body) {
  auto start = std::chrono::steady_clock::now();
  grpc::Status st;
  try {
    st = body();
  } catch (const std::exception& e) {
    Log(LogLevel::kError, "unexpected exception", {{"method", method}, {"error", e.what()}});
    st = grpc::Status(grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    Log(LogLevel::kError, "unexpected exception", {{"method", method}});
    st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error");
  }
  LogCall(method, user, document, st, start);
  return st;
}

void LogCall(const char* method, const std::string& user, const std::string& document,
             const grpc::Status& st, std::chrono::steady_clock::time_point start) {
  LogLevel level = st.ok() ? LogLevel::kInfo
                   : st.error_code() == grpc::StatusCode::INTERNAL ? LogLevel::kError
                                                                   : LogLevel::kInfo;
  // Nothing is formatted for a line the level leaves out.
  if (static_cast<int>(level) < static_cast<int>(GetLogLevel())) return;
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
  char latency[32];
  std::snprintf(latency, sizeof latency, "%.3f", ms);
  Log(level, "call",
      {{"method", method},
       {"user", user},
       {"document", document},
       {"code", std::string(StatusCodeName(static_cast<StatusCode>(st.error_code())))},
       {"latency_ms", latency}});
}

}  // namespace skeletonlab::server
