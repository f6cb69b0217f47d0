// Helpers for the security, limits and hostile-input tests: the real
// skeletonlab-server process with any flags and its log, users made with the
// server's own add-user command, channels with TLS and tokens, test
// certificates, raw bytes on the port, and the health check.
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server_test_util.h"
#include "testing/free_port.h"

namespace skeletonlab::testing {

// Reads a whole file ("" when it cannot be read).
std::string ReadFileText(const std::string& path);
void WriteFileText(const std::string& path, const std::string& text);

// PEM files for TLS tests, written into `dir`: a CA, a server certificate for
// localhost / 127.0.0.1 signed by it, a client certificate signed by it, and a
// client certificate signed by an unrelated CA.
struct TestCerts {
  std::string ca_cert;  // paths
  std::string server_cert, server_key;
  std::string client_cert, client_key;
  std::string stranger_cert, stranger_key;
};
// Aborts the test (ADD_FAILURE) and returns empty paths when OpenSSL fails.
TestCerts MakeTestCerts(const std::string& dir);

// How a test client reaches the server.
struct ChannelOptions {
  bool tls = false;
  std::string ca_cert;                  // PEM path, with tls
  std::string client_cert, client_key;  // PEM paths, optional
};
std::shared_ptr<grpc::Channel> MakeChannel(int port, const ChannelOptions& options = {});

// A context with a 30 s deadline and, when not empty, the bearer token and the
// x-skeletonlab-user metadata.
std::unique_ptr<grpc::ClientContext> WithToken(const std::string& token,
                                               const std::string& user = {});

// grpc.health.v1.Health/Check of the whole server: "SERVING", "NOT_SERVING",
// or the failed call's code name.
std::string Health(const std::shared_ptr<grpc::Channel>& channel,
                   std::chrono::milliseconds timeout = std::chrono::seconds(5));

// The skeletonlab-server binary as a child process on a free port, with its
// stderr in `dir`/server.log.
class ServerProcess {
 public:
  // Starts the server with --listen 127.0.0.1:PORT --data-dir DIR/data
  // --log-level info and `extra`; waits until health says SERVING through a
  // channel made with `channel` (fails the test otherwise).
  ServerProcess(std::string dir, std::vector<std::string> extra = {}, ChannelOptions channel = {});
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  bool running();  // still alive (reaps it when it exited)
  std::shared_ptr<grpc::Channel> channel() { return channel_; }
  // A new channel (a fresh connection) to the server.
  std::shared_ptr<grpc::Channel> NewChannel() const { return MakeChannel(port_, channel_options_); }
  std::string log() const { return ReadFileText(log_path_); }
  // Sends `sig` and waits for the exit: the exit status, or -signal.
  int Stop(int sig);

 private:
  std::string dir_, log_path_;
  std::vector<std::string> extra_;
  ChannelOptions channel_options_;
  int port_ = 0;
  pid_t pid_ = -1;
  std::shared_ptr<grpc::Channel> channel_;
};

// Runs `skeletonlab-server add-user NAME --auth-file FILE` and returns the
// token it printed (fails the test when the command fails).
std::string AddUserToken(const std::string& auth_file, const std::string& name);

// Runs a command line through the shell; returns its exit status and sets
// *output to its stdout (stderr goes to the test's stderr).
int RunCommand(const std::string& command, std::string* output);

// Sends raw bytes to 127.0.0.1:port on a new TCP connection, then reads what
// comes back for up to `wait` and closes. Returns the bytes read.
std::string SendRaw(int port, const std::string& bytes,
                    std::chrono::milliseconds wait = std::chrono::milliseconds(500));

// Raw HTTP/2, for hostile clients: frames, HPACK literals and gRPC requests
// written by hand, so that a test can send what no gRPC library would.
namespace h2 {
inline constexpr char kPreface[] = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";
enum FrameType : std::uint8_t {
  kData = 0,
  kHeaders = 1,
  kRstStream = 3,
  kSettings = 4,
  kPing = 6,
  kGoAway = 7,
  kWindowUpdate = 8,
};
enum Flags : std::uint8_t { kEndStream = 1, kAck = 1, kEndHeaders = 4 };
std::string Frame(std::uint8_t type, std::uint8_t flags, std::uint32_t stream,
                  const std::string& payload);
// A header field as an HPACK literal without indexing (no Huffman coding).
std::string Literal(const std::string& name, const std::string& value);
// The HEADERS block of a gRPC call to `path` ("/package.Service/Method").
std::string GrpcHeaders(const std::string& path, const std::string& token = {});
// A length-prefixed gRPC message.
std::string GrpcMessage(const std::string& bytes);
}  // namespace h2

// A raw TCP connection to 127.0.0.1:port.
class RawConnection {
 public:
  explicit RawConnection(int port);
  ~RawConnection();
  bool connected() const { return fd_ >= 0; }
  // False when the peer closed or the send failed.
  bool Send(const std::string& bytes);
  // What arrives within `wait` (stops early when the peer closes).
  std::string Read(std::chrono::milliseconds wait);
  // Whether the peer closed the connection within `wait`.
  bool ClosedByPeer(std::chrono::milliseconds wait);
  void Close();

 private:
  int fd_ = -1;
};

// A closed tube mesh along +x (length 4, radius 0.5) as OFF text, with about
// 2 x segments x (points + 1) faces.
std::string TubeOff(int points = 9, int segments = 12);

// A change feed read on a thread of its own, for tests that end streams.
struct Feed {
  std::unique_ptr<grpc::ClientContext> ctx;
  std::unique_ptr<grpc::ClientReader<v1::WatchEvent>> reader;
  std::thread thread;
  std::mutex mu;
  std::vector<v1::WatchEvent> events;
  grpc::Status status;
  std::atomic<bool> done{false};
  void Start(v1::DocumentService::Stub* stub, std::unique_ptr<grpc::ClientContext> c,
             const std::string& doc) {
    ctx = std::move(c);
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    v1::WatchRequest req;
    req.set_id(doc);
    reader = stub->Watch(ctx.get(), req);
    thread = std::thread([this] {
      v1::WatchEvent e;
      while (reader->Read(&e)) {
        std::lock_guard lock(mu);
        events.push_back(e);
      }
      status = reader->Finish();
      done = true;
    });
  }
  bool WaitDone(std::chrono::seconds timeout) {
    auto until = std::chrono::steady_clock::now() + timeout;
    while (!done && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return done;
  }
  ~Feed() {
    if (ctx) ctx->TryCancel();
    if (thread.joinable()) thread.join();
  }
};

inline std::set<std::string> PresentUsers(const v1::PresenceUpdate& p) {
  std::set<std::string> users;
  for (const auto& u : p.presence()) users.insert(u.user());
  return users;
}

}  // namespace skeletonlab::testing
