#include "testing/postgres_server.h"

#include <fcntl.h>
#include <libpq-fe.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>
#include <vector>

namespace skeletonlab::testing {
namespace {

namespace fs = std::filesystem;

// The role initdb creates as the superuser; the one to connect as.
constexpr char kRole[] = "postgres";
// How long the server may take to accept connections.
constexpr auto kStartTimeout = std::chrono::seconds(60);

// Who runs initdb and postgres: ourselves, or (when we are root, which both
// refuse) an unprivileged system user that the children become.
struct Account {
  bool switch_user = false;
  uid_t uid = 0;
  gid_t gid = 0;
  std::string name;
};

// A program to run, with its arguments and environment prepared before the
// fork (the child of a threaded process may only make async-signal-safe calls).
struct Program {
  Program(std::string p, std::vector<std::string> a, std::vector<std::string> e)
      : path(std::move(p)), args(std::move(a)), env(std::move(e)) {
    for (std::string& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    for (std::string& s : env) envp.push_back(s.data());
    envp.push_back(nullptr);
  }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  std::string path;
  std::vector<std::string> args, env;
  std::vector<char*> argv, envp;
};

bool Executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

// The directory holding initdb and postgres: $SKELETONLAB_POSTGRES_BINDIR when
// set, else Debian's for PostgreSQL 15, else the newest other Debian one.
std::string FindBinDir(std::string* error) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SKELETONLAB_POSTGRES_BINDIR"); env != nullptr && *env)
    candidates.push_back(env);
  candidates.push_back("/usr/lib/postgresql/15/bin");
  std::vector<std::pair<int, std::string>> others;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/usr/lib/postgresql", ec)) {
    int version = std::atoi(entry.path().filename().c_str());
    if (version > 0) others.emplace_back(version, (entry.path() / "bin").string());
  }
  std::sort(others.rbegin(), others.rend());
  for (auto& other : others) candidates.push_back(other.second);
  for (const std::string& dir : candidates)
    if (Executable(dir + "/initdb") && Executable(dir + "/postgres")) return dir;
  *error =
      "PostgreSQL is not installed: no initdb and postgres in /usr/lib/postgresql/15/bin "
      "(Debian package postgresql-15; scripts/setup installs it)";
  return {};
}

bool FindAccount(Account* account, std::string* error) {
  if (geteuid() != 0) {
    account->uid = geteuid();
    account->gid = getegid();
    struct passwd pw, *found = nullptr;
    char buf[4096];
    account->name = getpwuid_r(account->uid, &pw, buf, sizeof buf, &found) == 0 && found
                        ? found->pw_name
                        : "uid " + std::to_string(account->uid);
    return true;
  }
  // postgresql-common creates `postgres`; `nobody` is on every Debian system.
  for (const char* name : {"postgres", "nobody"}) {
    struct passwd pw, *found = nullptr;
    char buf[4096];
    if (getpwnam_r(name, &pw, buf, sizeof buf, &found) == 0 && found != nullptr &&
        found->pw_uid != 0) {
      account->switch_user = true;
      account->uid = found->pw_uid;
      account->gid = found->pw_gid;
      account->name = name;
      return true;
    }
  }
  *error =
      "running as root, and there is no user `postgres` or `nobody` to run PostgreSQL as "
      "(initdb and postgres refuse to run as root)";
  return false;
}

// Whether `account` can reach `dir` (search permission on it and every parent).
bool CanReach(const fs::path& dir, const Account& account) {
  if (!account.switch_user) return true;
  for (fs::path p = dir;; p = p.parent_path()) {
    struct stat st;
    if (stat(p.c_str(), &st) != 0) return false;
    const bool ok = (st.st_mode & S_IXOTH) ||
                    (st.st_uid == account.uid && (st.st_mode & S_IXUSR)) ||
                    (st.st_gid == account.gid && (st.st_mode & S_IXGRP));
    if (!ok) return false;
    if (p == p.parent_path()) return true;
  }
}

// A new directory for the cluster, owned by the account: under the system's
// temporary directory, or /tmp when that one's path is too long for a socket
// or out of the account's reach.
std::string MakeDirectory(const Account& account, std::string* error) {
  std::vector<fs::path> bases;
  std::error_code ec;
  fs::path tmp = fs::temp_directory_path(ec);
  if (!ec) bases.push_back(tmp);
  if (ec || tmp != "/tmp") bases.push_back("/tmp");
  for (const fs::path& base : bases) {
    std::string templ = (base / "skl-pg-XXXXXX").string();
    // The socket, DIR/.s.PGSQL.5432, must fit in a sockaddr_un.
    if (templ.size() + 16 >= sizeof(sockaddr_un{}.sun_path)) continue;
    if (!CanReach(base, account)) continue;
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (mkdtemp(buf.data()) == nullptr) {
      *error = "cannot create a directory in " + base.string() + ": " + std::strerror(errno);
      continue;
    }
    std::string dir = buf.data();
    if (account.switch_user && chown(dir.c_str(), account.uid, account.gid) != 0) {
      *error = "cannot give " + dir + " to " + account.name + ": " + std::strerror(errno);
      fs::remove_all(dir, ec);
      continue;
    }
    return dir;
  }
  if (error->empty())
    *error = "no temporary directory that " + account.name +
             " can reach with a path short enough for a Unix socket";
  return {};
}

// A descriptor moved to 10 or above, close-on-exec, so that the child's dup2
// onto 0..3 never overwrites one it still needs.
int High(int fd) {
  if (fd < 0) return fd;
  int high = fcntl(fd, F_DUPFD_CLOEXEC, 10);
  close(fd);
  return high;
}

// A fork that runs no atfork handlers (the child only execs or waits).
pid_t RawFork() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 34))
  return _Fork();
#else
  return fork();
#endif
}

// In a child: async-signal-safe calls only from here on.
[[noreturn]] void ChildFail(const char* what) {
  const char* reason = "";
  if (errno == EACCES || errno == EPERM) reason = " (permission denied)";
  if (errno == ENOENT) reason = " (no such file)";
  [[maybe_unused]] ssize_t n = write(2, what, std::strlen(what));
  n = write(2, reason, std::strlen(reason));
  n = write(2, "\n", 1);
  _exit(127);
}

void ResetSignals() {
  for (int sig : {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE, SIGCHLD, SIGUSR1, SIGUSR2})
    signal(sig, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
}

// Becomes the account (when switching), enters `dir` and runs `program`.
[[noreturn]] void BecomeAndExec(const Account& account, const char* dir, const Program& program) {
  ResetSignals();
  if (account.switch_user) {
    // Raw system calls: this process has one thread, and glibc's wrappers
    // would try to change the credentials of every thread it once had.
    if (syscall(SYS_setgroups, 0, nullptr) != 0 ||
        syscall(SYS_setresgid, account.gid, account.gid, account.gid) != 0 ||
        syscall(SYS_setresuid, account.uid, account.uid, account.uid) != 0)
      ChildFail("postgres_server: cannot become the user to run PostgreSQL as");
  }
  if (chdir(dir) != 0) ChildFail("postgres_server: cannot enter the cluster's directory");
  execve(program.path.c_str(), program.argv.data(), program.envp.data());
  ChildFail("postgres_server: cannot run a PostgreSQL program");
}

// Sets the child's 0 to /dev/null and 1, 2 to `log` (both >= 10).
void Redirect(int null_fd, int log_fd) {
  dup2(null_fd, 0);
  dup2(log_fd, 1);
  dup2(log_fd, 2);
}

bool OpenChildFiles(const std::string& log, int* null_fd, int* log_fd, std::string* error) {
  *null_fd = High(open("/dev/null", O_RDONLY | O_CLOEXEC));
  *log_fd = High(open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  if (*null_fd >= 0 && *log_fd >= 0) return true;
  *error = "cannot open " + log + " or /dev/null: " + std::strerror(errno);
  if (*null_fd >= 0) close(*null_fd);
  if (*log_fd >= 0) close(*log_fd);
  return false;
}

// Runs `program` as the account in `dir`, its output appended to `log`, and
// waits for it: true when it exited 0.
bool Run(const Account& account, const std::string& dir, const Program& program,
         const std::string& log, std::string* error) {
  int null_fd, log_fd;
  if (!OpenChildFiles(log, &null_fd, &log_fd, error)) return false;
  pid_t pid = RawFork();
  if (pid == 0) {
    Redirect(null_fd, log_fd);
    BecomeAndExec(account, dir.c_str(), program);
  }
  int fork_errno = errno;
  close(null_fd);
  close(log_fd);
  if (pid < 0) {
    *error = std::string("fork: ") + std::strerror(fork_errno);
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  *error = program.path + (WIFEXITED(status) ? " exited with status " +
                                                   std::to_string(WEXITSTATUS(status))
                                             : " was killed by signal " +
                                                   std::to_string(WTERMSIG(status)));
  return false;
}

// Starts the watchdog: a child of ours in a session of its own, whose child is
// the server. It stops the server (fast shutdown, then immediate, then
// SIGKILL) once the pipe whose write end *stop_fd is closes (our destructor,
// or our death), then execs `rm` on the directory. It exits by itself, with
// status 1, when the server exits first. Returns its pid, or -1.
pid_t StartWatchdog(const Account& account, const std::string& dir, const Program& postgres,
                    const Program& rm, const std::string& log, int* stop_fd,
                    std::string* error) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    *error = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  const int read_fd = High(fds[0]), write_fd = High(fds[1]);
  int null_fd, log_fd;
  if (read_fd < 0 || write_fd < 0 || !OpenChildFiles(log, &null_fd, &log_fd, error)) {
    if (error->empty()) *error = std::string("fcntl: ") + std::strerror(errno);
    close(read_fd);
    close(write_fd);
    return -1;
  }
  pid_t watchdog = RawFork();
  if (watchdog == 0) {
    // Out of our process group and session: a Ctrl-C or a kill of our group
    // reaches us, and the watchdog then stops the server in order.
    setsid();
    Redirect(null_fd, log_fd);
    dup2(read_fd, 3);
    // Nothing else of ours stays open here (notably not the pipe's write end).
    if (syscall(SYS_close_range, 4U, ~0U, 0U) != 0)
      for (int fd = 4; fd < 65536; ++fd) close(fd);
    ResetSignals();
    pid_t server = RawFork();
    if (server == 0) {
      close(3);
      BecomeAndExec(account, dir.c_str(), postgres);
    }
    if (server < 0) _exit(2);
    int status = 0;
    for (;;) {
      struct pollfd p = {3, POLLIN, 0};
      if (poll(&p, 1, 200) > 0) break;  // EOF (or a byte): stop
      if (waitpid(server, &status, WNOHANG) == server) _exit(1);
    }
    kill(server, SIGINT);  // fast shutdown
    for (int i = 0;; ++i) {
      pid_t done = waitpid(server, &status, WNOHANG);
      if (done == server || (done < 0 && errno != EINTR)) break;
      if (i == 600) kill(server, SIGQUIT);  // after 30 s: immediate shutdown
      if (i == 800) kill(server, SIGKILL);
      poll(nullptr, 0, 50);
    }
    execve(rm.path.c_str(), rm.argv.data(), rm.envp.data());
    _exit(0);
  }
  const int fork_errno = errno;
  close(read_fd);
  close(null_fd);
  close(log_fd);
  if (watchdog < 0) {
    close(write_fd);
    *error = std::string("fork: ") + std::strerror(fork_errno);
    return -1;
  }
  *stop_fd = write_fd;
  return watchdog;
}

std::string Tail(const std::string& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::string content((std::istreambuf_iterator<char>(in)), {});
  if (content.size() > bytes) content = "..." + content.substr(content.size() - bytes);
  return content;
}

// Percent-encodes all but unreserved characters (and '/' when `keep_slash`).
std::string Percent(const std::string& s, bool keep_slash) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' ||
        (keep_slash && c == '/')) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

// A value for a keyword/value connection string.
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}

std::vector<std::string> ChildEnvironment() {
  const char* path = std::getenv("PATH");
  // Nothing of ours (PGDATA, PGPORT, LANG, ...) reaches initdb and postgres.
  return {std::string("PATH=") + (path != nullptr ? path : "/usr/bin:/bin"), "LC_ALL=C"};
}

}  // namespace

std::unique_ptr<PostgresServer> PostgresServer::Start(std::string* error) {
  std::string ignored;
  if (error == nullptr) error = &ignored;
  error->clear();
  const std::string bin = FindBinDir(error);
  if (bin.empty()) return nullptr;
  Account account;
  if (!FindAccount(&account, error)) return nullptr;
  const std::string dir = MakeDirectory(account, error);
  if (dir.empty()) return nullptr;
  error->clear();  // of a temporary directory tried before
  // From here on the destructor removes the directory (and stops the server).
  std::unique_ptr<PostgresServer> server(new PostgresServer);
  server->dir_ = dir;
  server->user_ = kRole;
  const std::string data = dir + "/data";
  const std::string initdb_log = dir + "/initdb.log";
  const std::vector<std::string> env = ChildEnvironment();

  std::vector<std::string> initdb_args = {
      "initdb",          "--pgdata=" + data, "--auth=trust",  std::string("--username=") + kRole,
      "--encoding=UTF8", "--no-sync",        "--no-instructions"};
  // ICU's en-US collation, as a production cluster would have (see the header);
  // the C locale for the rest, which every system has.
  std::vector<std::string> icu_args = initdb_args;
  for (const char* a : {"--locale=C", "--locale-provider=icu", "--icu-locale=en-US"})
    icu_args.push_back(a);
  std::string run_error;
  if (!Run(account, dir, Program(bin + "/initdb", icu_args, env), initdb_log, &run_error)) {
    // A PostgreSQL without ICU: the C locale throughout.
    std::error_code ec;
    fs::remove_all(data, ec);
    initdb_args.push_back("--no-locale");
    std::string retry_error;
    if (!Run(account, dir, Program(bin + "/initdb", initdb_args, env), initdb_log,
             &retry_error)) {
      *error = "initdb failed (" + retry_error + ", as " + account.name + "):\n" +
               Tail(initdb_log, 4000);
      return nullptr;
    }
    std::fprintf(stderr,
                 "postgres_server: initdb with ICU failed (%s); the cluster collates in C\n",
                 run_error.c_str());
  }

  const std::string rm_path = Executable("/bin/rm") ? "/bin/rm" : "/usr/bin/rm";
  Program postgres(bin + "/postgres",
                   {"postgres", "-D", data, "-c", "listen_addresses=", "-c",
                    "unix_socket_directories=" + dir, "-c",
                    "port=" + std::to_string(server->port_)},
                   env);
  Program rm(rm_path, {"rm", "-rf", "--", dir}, env);
  const std::string log = dir + "/server.log";
  server->watchdog_ =
      StartWatchdog(account, dir, postgres, rm, log, &server->stop_fd_, error);
  if (server->watchdog_ < 0) return nullptr;

  const std::string conninfo = server->ConnectionString("postgres");
  const auto deadline = std::chrono::steady_clock::now() + kStartTimeout;
  for (;;) {
    if (PQping(conninfo.c_str()) == PQPING_OK) return server;
    int status = 0;
    if (waitpid(server->watchdog_, &status, WNOHANG) == server->watchdog_) {
      server->watchdog_ = -1;
      *error = "PostgreSQL (" + bin + "/postgres, as " + account.name +
               ") exited while starting; its log:\n" + Tail(log, 4000);
      return nullptr;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      *error = "PostgreSQL did not accept connections on " + dir + " within " +
               std::to_string(kStartTimeout.count()) + " s; its log:\n" + Tail(log, 4000);
      return nullptr;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

PostgresServer::~PostgresServer() {
  if (stop_fd_ >= 0) close(stop_fd_);  // the watchdog stops the server, removes dir_
  if (watchdog_ > 0) {
    int status = 0;
    while (waitpid(watchdog_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
}

std::string PostgresServer::ConnectionString(const std::string& name) const {
  return "host=" + Quoted(dir_) + " port=" + std::to_string(port_) + " user=" + Quoted(user_) +
         " dbname=" + Quoted(name) + " connect_timeout=10";
}

std::string PostgresServer::Uri(const std::string& name) const {
  return "postgresql:///" + Percent(name, false) + "?host=" + Percent(dir_, true) +
         "&port=" + std::to_string(port_) + "&user=" + Percent(user_, false);
}

std::string PostgresServer::CreateDatabase(const std::string& name, std::string* error) {
  std::string ignored;
  if (error == nullptr) error = &ignored;
  PGconn* conn = PQconnectdb(ConnectionString("postgres").c_str());
  if (PQstatus(conn) != CONNECTION_OK) {
    *error = std::string("cannot connect to the test server: ") + PQerrorMessage(conn);
    PQfinish(conn);
    return {};
  }
  char* ident = PQescapeIdentifier(conn, name.data(), name.size());
  if (ident == nullptr) {
    *error = std::string("bad database name: ") + PQerrorMessage(conn);
    PQfinish(conn);
    return {};
  }
  const std::string sql = std::string("CREATE DATABASE ") + ident;
  PQfreemem(ident);
  PGresult* result = PQexec(conn, sql.c_str());
  const bool ok = PQresultStatus(result) == PGRES_COMMAND_OK;
  if (!ok) *error = sql + ": " + PQerrorMessage(conn);
  PQclear(result);
  PQfinish(conn);
  return ok ? Uri(name) : std::string();
}

std::string PostgresServer::LogTail(std::size_t bytes) const {
  return Tail(dir_ + "/server.log", bytes);
}

}  // namespace skeletonlab::testing
