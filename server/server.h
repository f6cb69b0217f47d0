// SkeletonLabServer: the whole server in one object, so that main() and the
// tests start it the same way.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <string>
#include <condition_variable>
#include <thread>

#include "call_context.h"
#include "log.h"
#include "registry.h"
#include "services/services.h"
#include "store/store.h"

namespace skeletonlab::server {

struct ServerOptions {
  // host:port (port 0 picks a free one) or unix:PATH.
  std::string listen = "127.0.0.1:50051";
  std::string data_dir = "./skeletonlab-data";
  SyncMode sync = SyncMode::kNormal;
  // Allow a non-loopback address without authentication.
  bool insecure = false;
  std::size_t max_message_bytes = 64u << 20;
  Limits limits;
  std::size_t max_nodes = 5'000'000;
  std::size_t max_batch = 10'000;
  std::size_t watch_queue = 1024;
  int heartbeat_seconds = 5;
};

class SkeletonLabServer {
 public:
  // Opens the store, builds the services and starts listening.
  // FAILED_PRECONDITION for a non-loopback address without --insecure, a data
  // directory in use, or a store that is newer or corrupt; UNAVAILABLE when the
  // address cannot be bound.
  static StatusOr<std::unique_ptr<SkeletonLabServer>> Start(const ServerOptions& options);
  ~SkeletonLabServer();

  // The bound TCP port (0 for a Unix socket).
  int port() const { return port_; }
  // A channel to this server inside the process (tests).
  std::shared_ptr<grpc::Channel> InProcessChannel();
  // Graceful shutdown: health NOT_SERVING, refuse new calls, let in-flight
  // commands finish (up to `grace_seconds`), stop, close the store.
  void Shutdown(int grace_seconds = 10);
  // Blocks until Shutdown finished.
  void Wait();

 private:
  SkeletonLabServer() = default;

  std::unique_ptr<Store> store_;
  ClipboardStore<ops::Clipboard> clipboards_;
  std::unique_ptr<Registry> registry_;
  std::unique_ptr<Identity> identity_;
  ServiceEnv env_;
  std::atomic<bool> shutting_down_{false};
  std::vector<std::unique_ptr<grpc::Service>> services_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::thread heartbeat_;
  std::mutex stop_mu_;
  std::condition_variable stop_cv_;
  bool stopped_ = false;
};

// Whether `listen` is a loopback address or a Unix socket.
bool IsLoopback(const std::string& listen);

}  // namespace skeletonlab::server
