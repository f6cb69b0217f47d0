// A real skeletonlab-server process for client tests: a free loopback port, a
// temporary data directory, start (waiting until the health check says
// SERVING), SIGTERM or SIGKILL, and restart on the same port and data.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "testing/free_port.h"

namespace skeletonlab::testing {

class ServerProcess {
 public:
  // `extra_args` are passed to the server (e.g. {"--watch-queue", "4"}).
  explicit ServerProcess(std::vector<std::string> extra_args = {});
  ~ServerProcess();  // kills the server and removes the data directory
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Starts the server and waits up to 30 s until it serves; false on failure
  // (the log is in log()).
  bool Start();
  // SIGTERM and wait.
  void Stop();
  // SIGKILL and wait.
  void Kill();

  const std::string& address() const { return address_; }
  std::string log() const;

 private:
  std::vector<std::string> extra_args_;
  std::string dir_;
  std::string address_;
  pid_t pid_ = -1;
};

}  // namespace skeletonlab::testing
