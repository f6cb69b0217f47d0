#include "server_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "client/cpp/client.h"

#ifndef SKELETONLAB_SERVER_BINARY
#error "SKELETONLAB_SERVER_BINARY must name the skeletonlab-server binary"
#endif

namespace skeletonlab::testing {

ServerProcess::ServerProcess(std::vector<std::string> extra_args)
    : extra_args_(std::move(extra_args)) {
  char tmpl[] = "/tmp/skeletonlab-client-test-XXXXXX";
  dir_ = mkdtemp(tmpl);
  address_ = "127.0.0.1:" + std::to_string(FreePort());
}

ServerProcess::~ServerProcess() {
  Kill();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

bool ServerProcess::Start() {
  std::vector<std::string> args = {SKELETONLAB_SERVER_BINARY, "--listen",   address_,
                                   "--data-dir",              dir_ + "/data", "--log-level",
                                   "warning"};
  args.insert(args.end(), extra_args_.begin(), extra_args_.end());
  std::string log = dir_ + "/server.log";
  // Everything the child needs is made before fork: the test process has
  // threads, so the child may only call async-signal-safe functions.
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  pid_ = fork();
  if (pid_ == 0) {
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (fd >= 0) close(fd);
  if (pid_ < 0) return false;
  client::ConnectionOptions o;
  o.address = address_;
  o.timeout = std::chrono::milliseconds(1000);
  auto conn = client::Connection::Open(o);
  if (!conn.ok()) return false;
  client::Client c(*conn);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    auto h = c.CheckHealth();
    if (h.ok() && *h == client::HealthStatus::kServing) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

void ServerProcess::Stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

void ServerProcess::Kill() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

std::string ServerProcess::log() const {
  std::ifstream in(dir_ + "/server.log");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace skeletonlab::testing
