// What every handler needs about its call: who is calling, and the one guard
// that turns anything unexpected into INTERNAL, logs it, and writes the call's
// log line (method, user, document, code, latency).
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "log.h"
#include "skeletonlab/status.h"

namespace skeletonlab::server {

// Validates a user name from metadata: 1-64 characters of [A-Za-z0-9._@-].
bool ValidUserName(std::string_view name);

// A stream's registration for the revocation of its caller's credentials
// (Identity::WatchCredentials). Destroying it unregisters.
class CredentialWatch {
 public:
  virtual ~CredentialWatch() = default;
};

// How a stream ends when its caller's credentials are revoked while it is
// open (the user was removed from the auth file or given a new token):
// UNAUTHENTICATED, reason CREDENTIALS_REVOKED. The same code as a call that
// starts with those credentials, so that clients treat both alike (ask for a
// new token); the reason tells the two apart.
Status CredentialsRevoked();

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
  // A stream is authenticated once, when it starts, but may stay open for
  // hours: it registers here to learn when the credentials of its call stop
  // being valid, and then ends (with CredentialsRevoked). Registers
  // `on_revoke` for the credentials `context` carries, which must name `user`;
  // UNAUTHENTICATED, registering nothing, when they no longer do (revoked
  // since the stream checked them). `on_revoke` runs at most once, on the
  // thread that noticed the change, with no lock of the identity held; it may
  // run while or just after the returned watch is destroyed, so it must be
  // quick, must not block, and may touch only state it shares ownership of.
  virtual StatusOr<std::unique_ptr<CredentialWatch>> WatchCredentials(
      const grpc::ServerContextBase& context, const std::string& user,
      std::function<void()> on_revoke) const = 0;
};

// The single-user identity (no authentication file).
class LocalIdentity final : public Identity {
 public:
  StatusOr<std::string> UserOf(const grpc::ServerContextBase& context) const override;
  bool KnowsUser(const std::string& name) const override { return ValidUserName(name); }
  bool authenticates() const override { return false; }
  // Nothing to revoke: a watch that never fires.
  StatusOr<std::unique_ptr<CredentialWatch>> WatchCredentials(
      const grpc::ServerContextBase& context, const std::string& user,
      std::function<void()> on_revoke) const override;
};

// A stream's hold on its caller's credentials: made when the stream starts,
// it tells whether they were revoked since (Identity::WatchCredentials), so
// that the stream can end with CredentialsRevoked instead of outliving them.
// Thread-safe.
class StreamCredentials {
 public:
  // Watches the credentials of `context`, which name `user`. `on_revoke`
  // (optional) runs once they are revoked, after revoked() turned true, with
  // the constraints of WatchCredentials. UNAUTHENTICATED (CredentialsRevoked)
  // when they are revoked already.
  static StatusOr<std::unique_ptr<StreamCredentials>> Watch(
      const Identity& identity, const grpc::ServerContextBase& context, const std::string& user,
      std::function<void()> on_revoke = {});

  bool revoked() const { return revoked_->load(); }

 private:
  explicit StreamCredentials(std::shared_ptr<std::atomic<bool>> revoked)
      : revoked_(std::move(revoked)) {}

  const std::shared_ptr<std::atomic<bool>> revoked_;
  std::unique_ptr<CredentialWatch> watch_;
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
