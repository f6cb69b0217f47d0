// A connection to a skeletonlab-server: the channel with its credentials and
// keepalive, the per-call metadata (token, user) and deadlines, and
// cancellation.
//
//   ConnectionOptions o = ConnectionOptions::FromEnvironment();  // $SKELETONLAB_SERVER, ...
//   o.user = "alice";
//   Result<std::shared_ptr<Connection>> c = Connection::Open(o);
//
// Options:
//   address      host:port or unix:PATH; default 127.0.0.1:50051
//   token        sent as `authorization: Bearer <token>` on every call; empty: none
//   user         sent as `x-skeletonlab-user` (acting as another user on a server
//                without authentication); empty: none (the server says "local")
//   tls          TLS with the CA file (PEM; empty: the system's roots) and an
//                optional client certificate and key (PEM) for mutual TLS
//   timeout      deadline of unary calls (default 30 s)
//   long_timeout deadline of file transfers and long operations (default 1 h);
//                the change feed (Watch) has no deadline: keepalive pings find
//                a dead peer instead
//   keepalive_*  HTTP/2 keepalive ping interval (default 30 s) and how long to
//                wait for its answer (default 10 s), only while calls are open
//
// Errors: Open fails with INVALID_ARGUMENT when a TLS file cannot be read or
// only one of certificate and key is given. Connecting is lazy: an unreachable
// server shows as UNAVAILABLE on the first call.
//
// Thread-safety: a Connection is immutable after Open and may be shared by any
// number of threads; a CancelToken may be cancelled from any thread.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "client/cpp/result.h"

namespace skeletonlab::client {

struct TlsOptions {
  bool enabled = false;
  // PEM file of the root certificates to trust; empty: the system's.
  std::string ca_file;
  // PEM files of a client certificate and its private key (both or neither).
  std::string cert_file;
  std::string key_file;
  // Expected server name when it differs from the address's host (testing).
  std::string server_name;
};

struct ConnectionOptions {
  std::string address = "127.0.0.1:50051";
  std::string token;
  std::string user;
  TlsOptions tls;
  std::chrono::milliseconds timeout{30'000};
  std::chrono::milliseconds long_timeout{3'600'000};
  std::chrono::milliseconds keepalive_time{30'000};
  std::chrono::milliseconds keepalive_timeout{10'000};
  // Largest message accepted from the server (snapshots of big documents).
  int max_receive_bytes = 1 << 30;

  // Defaults, with address from $SKELETONLAB_SERVER and token from
  // $SKELETONLAB_TOKEN when they are set and not empty.
  static ConnectionOptions FromEnvironment();
};

// Cancels the calls it is given to (and every later one) when Cancel() is
// called, for instance from a Ctrl-C handler thread.
class CancelToken {
 public:
  CancelToken() = default;
  CancelToken(const CancelToken&) = delete;
  CancelToken& operator=(const CancelToken&) = delete;

  void Cancel();
  bool cancelled() const;

  // Used by the calls: registers a context for cancellation while it lives.
  // Returns false (and cancels the context) when the token is already
  // cancelled.
  bool Attach(grpc::ClientContext* context);
  void Detach(grpc::ClientContext* context);

 private:
  mutable std::mutex mu_;
  bool cancelled_ = false;
  std::set<grpc::ClientContext*> contexts_;
};

// Per-call options.
struct CallOptions {
  // Overrides the connection's deadline for this call; zero or negative: no
  // deadline.
  std::optional<std::chrono::milliseconds> timeout;
  // Cancels the call when cancelled.
  CancelToken* cancel = nullptr;
};

class Connection {
 public:
  static Result<std::shared_ptr<Connection>> Open(const ConnectionOptions& options);

  const ConnectionOptions& options() const { return options_; }
  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }

  // Sets the call's metadata and deadline: `call.timeout` when given, else
  // `default_timeout` (the caller passes options().timeout or long_timeout;
  // zero: none).
  void Prepare(grpc::ClientContext* context, std::chrono::milliseconds default_timeout,
               const CallOptions& call) const;

  // Waits until the channel is connected (true) or the timeout passes (false).
  bool WaitForConnected(std::chrono::milliseconds timeout) const;

 private:
  Connection(ConnectionOptions options, std::shared_ptr<grpc::Channel> channel)
      : options_(std::move(options)), channel_(std::move(channel)) {}
  ConnectionOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
};

// Attaches a context to a CancelToken for the lifetime of the scope.
class CancelScope {
 public:
  CancelScope(CancelToken* token, grpc::ClientContext* context);
  ~CancelScope();
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;
  // False when the token was cancelled before the call started.
  bool live() const { return live_; }

 private:
  CancelToken* token_;
  grpc::ClientContext* context_;
  bool live_ = true;
};

}  // namespace skeletonlab::client
