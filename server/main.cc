// skeletonlab-server: the SkeletonLab editing service.
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "auth.h"
#include "server.h"
#include "store/store.h"

namespace {

const char kUsage[] = R"(usage: skeletonlab-server [options]
       skeletonlab-server add-user NAME --auth-file FILE [--replace]
       skeletonlab-server remove-user NAME --auth-file FILE
       skeletonlab-server list-users --auth-file FILE

Serves SkeletonLab documents over gRPC (package skeletonlab.v1), keeping them in
an embedded store. Stops gracefully on SIGINT or SIGTERM.

add-user creates (or with --replace renews) a user in the auth file and prints
their token on stdout, once: the file keeps only a salted hash. remove-user
deletes a user (their token stops working). A running server re-reads the
file within a second of a change, and ends the open streams (watches, exports,
long operations) of a removed user or of a renewed token.

options:
  --listen ADDR        host:port or unix:PATH (default 127.0.0.1:50051); without
                       an auth file only loopback addresses or Unix sockets
  --auth-file FILE     users and token hashes (see add-user): every call then
                       needs `authorization: Bearer TOKEN`, and documents are
                       seen only by their owner and whom they share them with
  --tls-cert FILE      TLS: the server's certificate chain (PEM), with --tls-key
  --tls-key FILE       TLS: its private key (PEM)
  --tls-client-ca FILE TLS: accept only clients with a certificate signed by one
                       of these CAs (PEM)
  --data-dir DIR       where the embedded (SQLite) store lives (default
                       ./skeletonlab-data)
  --store URI          a PostgreSQL store instead: a libpq connection URI, e.g.
                       'postgresql:///skeletonlab?host=/run/postgresql&user=postgres'
                       (Unix-socket hosts included); not with --data-dir.
                       Several servers may share one database: each document
                       is then served by one of them at a time, and the others
                       forward its calls there (docs/instances.md)
  --advertise HOST:PORT  with --store: where the other servers reach this one
                       (default: the --listen address; required when that
                       is 0.0.0.0)
  --lease-seconds S    with --store: how long a document stays with a server
                       that stopped answering before another takes it over
                       (default 5; 0.1 to 600)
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
  --max-call-cpu-seconds N  CPU seconds one call may compute before it is
                       refused (RESOURCE_EXHAUSTED, CPU_BUDGET); 0: no limit
                       (default 300)
  --max-work-threads N threads the server's work may use at once (default 64)
  --max-history-bytes N  undo and redo steps kept in memory per document, in
                       bytes (default 67108864); older ones are read back
                       from the store when undone
  --max-server-history-bytes N  the same for all documents together, shared
                       equally among the loaded ones (default 1073741824)
  --watch-queue N      events queued per watcher before a resync (default 1024)
  --max-streams-per-connection N  calls open at once on one connection
                       (default 1024)
  --help               this text
)";

// add-user, remove-user and list-users.
int UserCommand(int argc, char** argv) {
  using namespace skeletonlab::server;
  std::string command = argv[1], name, auth_file;
  bool replace = false;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--auth-file" && i + 1 < argc) {
      auth_file = argv[++i];
    } else if (a.rfind("--auth-file=", 0) == 0) {
      auth_file = a.substr(12);
    } else if (a == "--replace" && command == "add-user") {
      replace = true;
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] != '-' && name.empty() && command != "list-users") {
      name = a;
    } else {
      std::fprintf(stderr, "skeletonlab-server %s: unexpected argument %s (see --help)\n",
                   command.c_str(), a.c_str());
      return 2;
    }
  }
  if (auth_file.empty() || (name.empty() && command != "list-users")) {
    std::fprintf(stderr, "skeletonlab-server %s: needs %s--auth-file FILE (see --help)\n",
                 command.c_str(), command == "list-users" ? "" : "NAME and ");
    return 2;
  }
  if (command == "add-user") {
    skeletonlab::StatusOr<std::string> token = AddUser(auth_file, name, replace);
    if (!token.ok()) {
      std::fprintf(stderr, "skeletonlab-server add-user: %s\n", token.status().ToString().c_str());
      return 1;
    }
    std::printf("%s\n", token->c_str());
    std::fflush(stdout);
    std::fprintf(stderr,
                 "skeletonlab-server: %s user %s in %s; the token above is shown only now "
                 "(give it to the client as --token or $SKELETONLAB_TOKEN)\n",
                 replace ? "renewed" : "added", name.c_str(), auth_file.c_str());
    return 0;
  }
  if (command == "remove-user") {
    skeletonlab::Status st = RemoveUser(auth_file, name);
    if (!st.ok()) {
      std::fprintf(stderr, "skeletonlab-server remove-user: %s\n", st.ToString().c_str());
      return 1;
    }
    std::fprintf(stderr, "skeletonlab-server: removed user %s from %s\n", name.c_str(),
                 auth_file.c_str());
    return 0;
  }
  skeletonlab::StatusOr<AuthTable> table = ReadAuthFile(auth_file);
  if (!table.ok()) {
    std::fprintf(stderr, "skeletonlab-server list-users: %s\n", table.status().ToString().c_str());
    return 1;
  }
  for (const auto& [user, entry] : *table) std::printf("%s\n", user.c_str());
  return 0;
}

bool ParseSize(const char* s, std::size_t* out) {
  char* end = nullptr;
  unsigned long long v = std::strtoull(s, &end, 10);
  if (end == s || *end != '\0') return false;
  *out = static_cast<std::size_t>(v);
  return true;
}

}  // namespace

namespace {

// Large documents are built from large allocations: backed by transparent huge
// pages (where the kernel offers them on request, madvise mode), a 1 000 000-node
// import takes a few hundred page faults instead of a hundred thousand. glibc
// reads its tunables at start only, so the server starts itself again, once,
// with glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES.
// SKELETONLAB_NO_HUGEPAGES=1 leaves the allocator as it is.
void UseHugePages(char** argv) {
  const char* off = std::getenv("SKELETONLAB_NO_HUGEPAGES");
  if (off && *off && std::strcmp(off, "0") != 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  std::string value = tunables ? tunables : "";
  if (value.find("glibc.malloc.hugetlb") != std::string::npos) return;
  value += value.empty() ? "glibc.malloc.hugetlb=1" : ":glibc.malloc.hugetlb=1";
  // The binary by its own path, so that the process keeps its name.
  char self[4096];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return;
  self[n] = '\0';
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv(self, argv);
  // Not possible here: go on without.
  if (tunables) setenv("GLIBC_TUNABLES", tunables, 1);
  else unsetenv("GLIBC_TUNABLES");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace skeletonlab::server;
  UseHugePages(argv);
  if (argc >= 2 &&
      (std::strcmp(argv[1], "add-user") == 0 || std::strcmp(argv[1], "remove-user") == 0 ||
       std::strcmp(argv[1], "list-users") == 0))
    return UserCommand(argc, argv);
  ServerOptions o;
  bool data_dir_given = false, sync_given = false, advertise_given = false;
  std::size_t max_streams = static_cast<std::size_t>(o.max_streams_per_connection);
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
      data_dir_given = true;
    } else if ((a == "--store" || a.rfind("--store=", 0) == 0) && (v = value("--store"))) {
      if (!skeletonlab::server::IsPostgresUri(v)) {
        std::fprintf(stderr,
                     "skeletonlab-server: --store takes a postgresql:// URI (the embedded "
                     "store is --data-dir DIR)\n");
        return 2;
      }
      o.store_uri = v;
    } else if ((a == "--advertise" || a.rfind("--advertise=", 0) == 0) &&
               (v = value("--advertise"))) {
      if (std::strlen(v) == 0 || std::strchr(v, ':') == nullptr) {
        std::fprintf(stderr, "skeletonlab-server: --advertise takes HOST:PORT or unix:PATH\n");
        return 2;
      }
      o.advertise = v;
      advertise_given = true;
    } else if ((a == "--lease-seconds" || a.rfind("--lease-seconds=", 0) == 0) &&
               (v = value("--lease-seconds"))) {
      char* end = nullptr;
      double seconds = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(seconds >= 0.1 && seconds <= 600)) {
        std::fprintf(stderr, "skeletonlab-server: --lease-seconds is a number from 0.1 to 600\n");
        return 2;
      }
      o.lease = std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000));
      advertise_given = true;
    } else if ((a == "--auth-file" || a.rfind("--auth-file=", 0) == 0) &&
               (v = value("--auth-file"))) {
      o.auth_file = v;
    } else if ((a == "--tls-cert" || a.rfind("--tls-cert=", 0) == 0) && (v = value("--tls-cert"))) {
      o.tls_cert = v;
    } else if ((a == "--tls-key" || a.rfind("--tls-key=", 0) == 0) && (v = value("--tls-key"))) {
      o.tls_key = v;
    } else if ((a == "--tls-client-ca" || a.rfind("--tls-client-ca=", 0) == 0) &&
               (v = value("--tls-client-ca"))) {
      o.tls_client_ca = v;
    } else if ((a == "--sync" || a.rfind("--sync=", 0) == 0) && (v = value("--sync"))) {
      sync_given = true;
      if (std::strcmp(v, "full") == 0) {
        o.sync = skeletonlab::server::SyncMode::kFull;
      } else if (std::strcmp(v, "normal") == 0) {
        o.sync = skeletonlab::server::SyncMode::kNormal;
      } else {
        std::fprintf(stderr, "skeletonlab-server: --sync is normal or full\n");
        return 2;
      }
    } else if ((a == "--max-call-cpu-seconds" || a.rfind("--max-call-cpu-seconds=", 0) == 0) &&
               (v = value("--max-call-cpu-seconds"))) {
      char* end = nullptr;
      double seconds = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(seconds >= 0) || seconds > 1e7) {
        std::fprintf(stderr, "skeletonlab-server: --max-call-cpu-seconds is a number of seconds >= 0\n");
        return 2;
      }
      o.limits.max_call_cpu_seconds = seconds;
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
               (r = size_flag("--watch-queue", &o.watch_queue)) != 0 ||
               (r = size_flag("--max-work-threads", &o.max_work_threads)) != 0 ||
               (r = size_flag("--max-history-bytes", &o.max_history_bytes)) != 0 ||
               (r = size_flag("--max-server-history-bytes", &o.max_server_history_bytes)) != 0 ||
               (r = size_flag("--max-streams-per-connection", &max_streams)) != 0) {
      if (r < 0) return 2;
    } else {
      std::fprintf(stderr, "skeletonlab-server: unknown option %s (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (max_streams == 0 || max_streams > 1'000'000) {
    std::fprintf(stderr, "skeletonlab-server: --max-streams-per-connection is 1 to 1000000\n");
    return 2;
  }
  o.max_streams_per_connection = static_cast<int>(max_streams);
  if (data_dir_given && !o.store_uri.empty()) {
    std::fprintf(stderr, "skeletonlab-server: --store and --data-dir name two stores; give one\n");
    return 2;
  }
  if (advertise_given && o.store_uri.empty()) {
    std::fprintf(stderr,
                 "skeletonlab-server: --advertise and --lease-seconds are for servers sharing a "
                 "PostgreSQL --store\n");
    return 2;
  }
  if (!o.store_uri.empty() && o.advertise.empty() && !skeletonlab::server::IsLoopback(o.listen)) {
    const std::string host = o.listen.substr(0, o.listen.rfind(':'));
    if (host == "0.0.0.0" || host == "[::]" || host == "::" || host.empty()) {
      std::fprintf(stderr,
                   "skeletonlab-server: --listen %s names no address the other servers sharing "
                   "the store can reach: give --advertise HOST:PORT\n",
                   o.listen.c_str());
      return 2;
    }
  }
  if (sync_given && !o.store_uri.empty()) {
    std::fprintf(stderr,
                 "skeletonlab-server: --sync is for the embedded store; a PostgreSQL store is as "
                 "durable as its synchronous_commit setting\n");
    return 2;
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
