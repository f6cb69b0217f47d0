// What every handler needs about its call: who is calling, and the one guard
// that turns anything unexpected into INTERNAL, logs it, and writes the call's
// log line (method, user, document, code, latency).
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <exception>
#include <functional>
#include <string>

#include "log.h"
#include "skeletonlab/status.h"

namespace skeletonlab::server {

// Validates a user name from metadata: 1-64 characters of [A-Za-z0-9._@-].
bool ValidUserName(std::string_view name);

// Identifies the caller of a call. Without authentication the server is
// single-user: the caller is "local", or the name in the x-skeletonlab-user
// metadata (for trying several users on one machine). With authentication the
// token decides (see auth.h).
class Identity {
 public:
  virtual ~Identity() = default;
  // UNAUTHENTICATED when the call carries no valid credentials.
  virtual StatusOr<std::string> UserOf(const grpc::ServerContextBase& context) const = 0;
  // Whether `name` is a user of this server (documents are shared only with
  // users that exist). Without authentication every valid name is.
  virtual bool KnowsUser(const std::string& name) const = 0;
  // True when callers prove who they are (tokens); false in single-user mode.
  virtual bool authenticates() const = 0;
};

// The single-user identity (no authentication file).
class LocalIdentity final : public Identity {
 public:
  StatusOr<std::string> UserOf(const grpc::ServerContextBase& context) const override;
  bool KnowsUser(const std::string& name) const override { return ValidUserName(name); }
  bool authenticates() const override { return false; }
};

// Runs `body` for a call and returns its status; exceptions become INTERNAL
// (logged). Writes the call's log line with the values `user` and `document`
// hold when `body` returns (the body fills them in).
grpc::Status Guarded(const char* method, const std::string& user, const std::string& document,
                     const std::function<grpc::Status()>& body);

// Logs a finished streaming call.
void LogCall(const char* method, const std::string& user, const std::string& document,
             const grpc::Status& status, std::chrono::steady_clock::time_point start);

}  // namespace skeletonlab::server
