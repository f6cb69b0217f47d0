#include "security_test_util.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <grpcpp/generic/generic_stub.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "skeletonlab/mesh/shapes.h"
#include "test_certs.h"

namespace skeletonlab::testing {

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFileText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

TestCerts MakeTestCerts(const std::string& dir) {
  TestCerts c{dir + "/ca.pem",     dir + "/server.pem",   dir + "/server.key",  dir + "/client.pem",
              dir + "/client.key", dir + "/stranger.pem", dir + "/stranger.key"};
  std::string error;
  if (!WriteTestCerts(dir, &error)) {
    ADD_FAILURE() << "could not make the test certificates: " << error;
    return {};
  }
  return c;
}

std::shared_ptr<grpc::Channel> MakeChannel(int port, const ChannelOptions& o) {
  std::shared_ptr<grpc::ChannelCredentials> creds;
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(1 << 30);
  args.SetMaxSendMessageSize(-1);
  // Each channel its own connection, so that tests of one do not disturb another.
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  std::string target = "127.0.0.1:" + std::to_string(port);
  if (o.tls) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ReadFileText(o.ca_cert);
    if (!o.client_cert.empty()) {
      ssl.pem_cert_chain = ReadFileText(o.client_cert);
      ssl.pem_private_key = ReadFileText(o.client_key);
    }
    creds = grpc::SslCredentials(ssl);
    target = "localhost:" + std::to_string(port);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  return grpc::CreateCustomChannel(target, creds, args);
}

std::unique_ptr<grpc::ClientContext> WithToken(const std::string& token, const std::string& user) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  if (!token.empty()) ctx->AddMetadata("authorization", "Bearer " + token);
  if (!user.empty()) ctx->AddMetadata("x-skeletonlab-user", user);
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  return ctx;
}

std::string Health(const std::shared_ptr<grpc::Channel>& channel,
                   std::chrono::milliseconds timeout) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + timeout);
  // A hostile input may have closed the channel's connection: the probe asks
  // whether the server answers, so it waits for a new one within `timeout`.
  ctx.set_wait_for_ready(true);
  grpc::Slice empty("");
  grpc::ByteBuffer request(&empty, 1), response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status st) { done.set_value(std::move(st)); });
  grpc::Status st = done.get_future().get();
  if (!st.ok()) return std::string(StatusCodeName(static_cast<StatusCode>(st.error_code())));
  std::vector<grpc::Slice> slices;
  response.Dump(&slices);
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  // HealthCheckResponse { ServingStatus status = 1; }: 08 <status>.
  if (bytes.empty()) return "UNKNOWN";
  if (bytes.size() == 2 && bytes[0] == 0x08) {
    switch (bytes[1]) {
      case 1:
        return "SERVING";
      case 2:
        return "NOT_SERVING";
      case 3:
        return "SERVICE_UNKNOWN";
    }
  }
  return "UNKNOWN";
}

ServerProcess::ServerProcess(std::string dir, std::vector<std::string> extra,
                             ChannelOptions channel)
    : dir_(std::move(dir)), extra_(std::move(extra)), channel_options_(std::move(channel)) {
  log_path_ = dir_ + "/server.log";
  // A port found free may be taken by a parallel test before the server binds
  // it: then the server exits and another port is tried.
  for (int attempt = 0; attempt < 5; ++attempt) {
    port_ = FreePort();
    pid_ = fork();
    if (pid_ == 0) {
      int fd = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        dup2(fd, 2);
        close(fd);
      }
      std::string listen = "127.0.0.1:" + std::to_string(port_);
      std::vector<std::string> args = {SKELETONLAB_SERVER_BINARY,
                                       "--listen",
                                       listen,
                                       "--data-dir",
                                       dir_ + "/data",
                                       "--log-level",
                                       "info"};
      args.insert(args.end(), extra_.begin(), extra_.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    channel_ = MakeChannel(port_, channel_options_);
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      if (!running()) break;
      if (Health(channel_, std::chrono::milliseconds(500)) == "SERVING") return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (running() || log().find("cannot listen") == std::string::npos) break;
  }
  ADD_FAILURE() << "the server did not come up; its log:\n" << log();
}

bool ServerProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    return false;
  }
  return true;
}

int ServerProcess::Stop(int sig) {
  if (pid_ <= 0) return 0;
  kill(pid_, sig);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return -WTERMSIG(status);
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) Stop(SIGKILL);
}

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  FILE* p = popen(command.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output->append(buf, n);
  int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string AddUserToken(const std::string& auth_file, const std::string& name) {
  std::string out;
  int rc = RunCommand(
      std::string(SKELETONLAB_SERVER_BINARY) + " add-user " + name + " --auth-file " + auth_file,
      &out);
  EXPECT_EQ(rc, 0) << "add-user " << name << " failed";
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  EXPECT_EQ(out.find('\n'), std::string::npos) << "add-user printed more than the token: " << out;
  return out;
}

std::string SendRaw(int port, const std::string& bytes, std::chrono::milliseconds wait) {
  RawConnection c(port);
  if (!c.connected()) return std::string();
  c.Send(bytes);
  return c.Read(wait);
}

namespace h2 {

std::string Frame(std::uint8_t type, std::uint8_t flags, std::uint32_t stream,
                  const std::string& payload) {
  std::string f;
  std::size_t n = payload.size();
  f.push_back(static_cast<char>((n >> 16) & 0xff));
  f.push_back(static_cast<char>((n >> 8) & 0xff));
  f.push_back(static_cast<char>(n & 0xff));
  f.push_back(static_cast<char>(type));
  f.push_back(static_cast<char>(flags));
  f.push_back(static_cast<char>((stream >> 24) & 0x7f));
  f.push_back(static_cast<char>((stream >> 16) & 0xff));
  f.push_back(static_cast<char>((stream >> 8) & 0xff));
  f.push_back(static_cast<char>(stream & 0xff));
  return f + payload;
}

namespace {
// An HPACK integer with a 7-bit prefix (the string length; H bit clear).
void AppendLength(std::string* out, std::size_t n) {
  if (n < 127) {
    out->push_back(static_cast<char>(n));
    return;
  }
  out->push_back(127);
  n -= 127;
  while (n >= 128) {
    out->push_back(static_cast<char>((n & 0x7f) | 0x80));
    n >>= 7;
  }
  out->push_back(static_cast<char>(n));
}
}  // namespace

std::string Literal(const std::string& name, const std::string& value) {
  std::string out(1, '\0');
  AppendLength(&out, name.size());
  out += name;
  AppendLength(&out, value.size());
  out += value;
  return out;
}

std::string GrpcHeaders(const std::string& path, const std::string& token) {
  std::string block = Literal(":method", "POST") + Literal(":scheme", "http") +
                      Literal(":path", path) + Literal(":authority", "localhost") +
                      Literal("content-type", "application/grpc") + Literal("te", "trailers");
  if (!token.empty()) block += Literal("authorization", "Bearer " + token);
  return block;
}

std::string GrpcMessage(const std::string& bytes) {
  std::string m(1, '\0');
  std::uint32_t n = static_cast<std::uint32_t>(bytes.size());
  m.push_back(static_cast<char>(n >> 24));
  m.push_back(static_cast<char>((n >> 16) & 0xff));
  m.push_back(static_cast<char>((n >> 8) & 0xff));
  m.push_back(static_cast<char>(n & 0xff));
  return m + bytes;
}

}  // namespace h2

RawConnection::RawConnection(int port) {
  fd_ = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) Close();
}

RawConnection::~RawConnection() { Close(); }

void RawConnection::Close() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

bool RawConnection::Send(const std::string& bytes) {
  if (fd_ < 0) return false;
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    ssize_t n = send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

std::string RawConnection::Read(std::chrono::milliseconds wait) {
  std::string got;
  if (fd_ < 0) return got;
  auto until = std::chrono::steady_clock::now() + wait;
  char buf[16384];
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    until - std::chrono::steady_clock::now())
                    .count();
    if (left <= 0) break;
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) break;
    ssize_t n = recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  return got;
}

bool RawConnection::ClosedByPeer(std::chrono::milliseconds wait) {
  if (fd_ < 0) return true;
  auto until = std::chrono::steady_clock::now() + wait;
  char buf[16384];
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    until - std::chrono::steady_clock::now())
                    .count();
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    int r = poll(&p, 1, static_cast<int>(left));
    if (r < 0) return true;
    if (r == 0) return false;
    ssize_t n = recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return true;
  }
}

std::string TubeOff(int points, int segments) {
  std::vector<Vec3> axis;
  for (int i = 0; i < points; ++i) axis.emplace_back(4.0 * i / (points - 1), 0.0, 0.0);
  double radius = 0.5;
  TriangleMesh m = MakeTubeMesh(axis, std::span<const double>(&radius, 1), segments);
  std::ostringstream off;
  off.precision(17);
  off << "OFF\n" << m.vertices.size() << " " << m.faces.size() << " 0\n";
  for (const Vec3& v : m.vertices) off << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Face& f : m.faces) off << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  return off.str();
}

}  // namespace skeletonlab::testing
