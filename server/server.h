// SkeletonLabServer: the whole server in one object, so that main() and the
// tests start it the same way.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <string>
#include <thread>

#include "call_context.h"
#include "forwarding.h"
#include "log.h"
#include "registry.h"
#include "services/services.h"
#include "store/store.h"
#include "work_pool.h"

namespace skeletonlab::server {

struct ServerOptions {
  // host:port (port 0 picks a free one) or unix:PATH.
  std::string listen = "127.0.0.1:50051";
  std::string data_dir = "./skeletonlab-data";
  // A PostgreSQL store instead of the embedded one under data_dir: a libpq
  // connection URI (postgresql://...). Empty: SQLite under data_dir.
  std::string store_uri;
  // With a PostgreSQL store, several instances may serve the same documents
  // (docs/instances.md): the address the others forward this instance's
  // documents' calls to. Empty: `listen` (with the bound port when it is 0).
  std::string advertise;
  // How long a document's lease lasts without renewal: after the holder
  // dies, another instance takes the document over within about this long.
  std::chrono::milliseconds lease = std::chrono::seconds(5);
  SyncMode sync = SyncMode::kNormal;
  // Allow a non-loopback address without authentication.
  bool insecure = false;
  // The auth file (auth.h): with one, every call needs a bearer token and
  // documents are visible to their owner and the users they are shared with;
  // empty: single-user mode.
  std::string auth_file;
  // How often the auth file is checked for changes. A change that removes a
  // user or gives them a new token ends their open streams (Watch, exports,
  // long operations) within this interval, with UNAUTHENTICATED
  // (CREDENTIALS_REVOKED).
  std::chrono::milliseconds auth_recheck = std::chrono::seconds(1);
  // TLS: the server's PEM certificate chain and private key (both or neither).
  std::string tls_cert;
  std::string tls_key;
  // With TLS: a PEM bundle of the CAs whose client certificates are accepted;
  // set, every client must present a certificate signed by one of them.
  std::string tls_client_ca;
  // HTTP/2 streams (calls) one connection may have open at once.
  int max_streams_per_connection = 1024;
  std::size_t max_message_bytes = 64u << 20;
  Limits limits;
  std::size_t max_nodes = 5'000'000;
  std::size_t max_batch = 10'000;
  std::size_t watch_queue = 1024;
  int heartbeat_seconds = 5;
  // Bytes of undo and redo steps a document holds in memory (older steps are
  // read back from the store when undone).
  std::size_t max_history_bytes = 64u << 20;
  // The same for all documents together (each loaded one gets an equal share).
  std::size_t max_server_history_bytes = std::size_t{1} << 30;
  // Threads handlers' work may use at once (work_pool.h); more work queues.
  std::size_t max_work_threads = 64;
};

class SkeletonLabServer {
 public:
  // Opens the store, builds the services and starts listening.
  // FAILED_PRECONDITION for a non-loopback address without an auth file or
  // --insecure, a data directory in use, or a store that is newer or corrupt;
  // NOT_FOUND / INVALID_ARGUMENT for a missing or malformed auth file;
  // INVALID_ARGUMENT for TLS options that do not go together or files that
  // cannot be read; UNAVAILABLE when the address cannot be bound (or the TLS
  // certificate and key do not match).
  static StatusOr<std::unique_ptr<SkeletonLabServer>> Start(const ServerOptions& options);
  ~SkeletonLabServer();

  // The bound TCP port (0 for a Unix socket).
  int port() const { return port_; }
  // A channel to this server inside the process (tests).
  std::shared_ptr<grpc::Channel> InProcessChannel();
  // Graceful shutdown: health NOT_SERVING (for good: nothing sets it back),
  // refuse new calls with UNAVAILABLE, end the change feeds, let in-flight
  // commands finish (up to `grace_seconds`), stop, close the store.
  void Shutdown(int grace_seconds = 10);
  // Whether callers must authenticate (an auth file was given).
  bool authenticates() const { return identity_ && identity_->authenticates(); }
  // Blocks until Shutdown finished.
  void Wait();

 private:
  SkeletonLabServer() = default;

  std::unique_ptr<Store> store_;
  std::unique_ptr<Forwarder> forwarder_;  // shared stores only
  ClipboardStore<ops::Clipboard> clipboards_;
  std::unique_ptr<Registry> registry_;
  std::unique_ptr<Identity> identity_;
  // After registry_ (its tasks use it), before server_ (destroyed first, once
  // every call finished).
  std::unique_ptr<WorkPool> pool_;
  ServiceEnv env_;
  std::atomic<bool> shutting_down_{false};
  std::vector<std::unique_ptr<grpc::Service>> services_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::thread heartbeat_;
  std::thread auth_reload_;  // with an auth file: AuthIdentity::Reload every auth_recheck
  std::thread leases_;       // shared stores: Registry::RenewLeases, five times a lease
  std::mutex stop_mu_;
  std::condition_variable stop_cv_;
  bool stopped_ = false;
};

// Whether `listen` is a loopback address or a Unix socket.
bool IsLoopback(const std::string& listen);

}  // namespace skeletonlab::server
