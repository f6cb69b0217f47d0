// skeletonlab-server: the SkeletonLab editing service.
#include <signal.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "server.h"

namespace {

const char kUsage[] = R"(usage: skeletonlab-server [options]

Serves SkeletonLab documents over gRPC (package skeletonlab.v1), keeping them in
an embedded store. Stops gracefully on SIGINT or SIGTERM.

options:
  --listen ADDR        host:port or unix:PATH (default 127.0.0.1:50051); without
                       authentication only loopback addresses or Unix sockets
  --data-dir DIR       where the store lives (default ./skeletonlab-data)
  --sync MODE          normal (an acknowledged edit survives a crash of the
                       server) or full (it also survives power loss); default normal
  --log-level LEVEL    debug, info, warning or error (default info)
  --insecure           allow a non-loopback --listen address without authentication
  --max-nodes N        nodes per document (default 5000000)
  --max-batch N        commands per batch (default 10000)
  --max-message-bytes N  largest request (default 67108864)
  --max-mesh-faces N   faces per mesh (default 5000000)
  --max-watchers N     watchers per document (default 256)
  --max-long-calls N   concurrent long operations per user (default 2)
  --watch-queue N      events queued per watcher before a resync (default 1024)
  --help               this text
)";

bool ParseSize(const char* s, std::size_t* out) {
  char* end = nullptr;
  unsigned long long v = std::strtoull(s, &end, 10);
  if (end == s || *end != '\0') return false;
  *out = static_cast<std::size_t>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace skeletonlab::server;
  ServerOptions o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      std::string prefix = std::string(name) + "=";
      if (a.rfind(prefix, 0) == 0) return argv[i] + prefix.size();
      if (a == name && i + 1 < argc) return argv[++i];
      return nullptr;
    };
    auto size_flag = [&](const char* name, std::size_t* out) -> int {
      if (a != name && a.rfind(std::string(name) + "=", 0) != 0) return 0;
      const char* v = value(name);
      if (!v || !ParseSize(v, out)) {
        std::fprintf(stderr, "skeletonlab-server: %s needs a number\n", name);
        return -1;
      }
      return 1;
    };
    const char* v;
    int r;
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--insecure") {
      o.insecure = true;
    } else if ((a == "--listen" || a.rfind("--listen=", 0) == 0) && (v = value("--listen"))) {
      o.listen = v;
    } else if ((a == "--data-dir" || a.rfind("--data-dir=", 0) == 0) && (v = value("--data-dir"))) {
      o.data_dir = v;
    } else if ((a == "--sync" || a.rfind("--sync=", 0) == 0) && (v = value("--sync"))) {
      if (std::strcmp(v, "full") == 0) {
        o.sync = skeletonlab::server::SyncMode::kFull;
      } else if (std::strcmp(v, "normal") == 0) {
        o.sync = skeletonlab::server::SyncMode::kNormal;
      } else {
        std::fprintf(stderr, "skeletonlab-server: --sync is normal or full\n");
        return 2;
      }
    } else if ((a == "--log-level" || a.rfind("--log-level=", 0) == 0) &&
               (v = value("--log-level"))) {
      LogLevel level;
      if (!ParseLogLevel(v, &level)) {
        std::fprintf(stderr, "skeletonlab-server: --log-level is debug, info, warning or error\n");
        return 2;
      }
      SetLogLevel(level);
    } else if ((r = size_flag("--max-nodes", &o.max_nodes)) != 0 ||
               (r = size_flag("--max-batch", &o.max_batch)) != 0 ||
               (r = size_flag("--max-message-bytes", &o.max_message_bytes)) != 0 ||
               (r = size_flag("--max-mesh-faces", &o.limits.max_mesh_faces)) != 0 ||
               (r = size_flag("--max-watchers", &o.limits.max_watchers_per_document)) != 0 ||
               (r = size_flag("--max-long-calls", &o.limits.max_long_calls_per_user)) != 0 ||
               (r = size_flag("--watch-queue", &o.watch_queue)) != 0) {
      if (r < 0) return 2;
    } else {
      std::fprintf(stderr, "skeletonlab-server: unknown option %s (see --help)\n", argv[i]);
      return 2;
    }
  }
  // Signals are taken by a thread with sigwait, so shutdown runs outside a handler.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);

  auto server = SkeletonLabServer::Start(o);
  if (!server.ok()) {
    std::fprintf(stderr, "skeletonlab-server: %s\n", server.status().ToString().c_str());
    return 1;
  }
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&set, &sig);
    Log(LogLevel::kInfo, "shutting down", {{"signal", sig == SIGINT ? "SIGINT" : "SIGTERM"}});
    (*server)->Shutdown();
  });
  (*server)->Wait();
  waiter.join();
  server->reset();
  return 0;
}
