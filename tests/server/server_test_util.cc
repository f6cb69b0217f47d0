#include "server_test_util.h"

#include <random>

namespace skeletonlab::testing {

TempDir::TempDir() {
  std::random_device rd;
  std::filesystem::path p = std::filesystem::temp_directory_path() /
                            ("skeletonlab-test-" + std::to_string(rd()) + std::to_string(rd()));
  std::filesystem::create_directories(p);
  path_ = p.string();
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

TestServer::TestServer(std::string data_dir) {
  if (data_dir.empty()) {
    owned_dir_ = std::make_unique<TempDir>();
    data_dir_ = owned_dir_->path() + "/data";
  } else {
    data_dir_ = std::move(data_dir);
  }
  Restart();
}

void TestServer::Restart() {
  channel_.reset();
  server_.reset();
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.data_dir = data_dir_;
  o.heartbeat_seconds = 1;
  server::SetLogLevel(server::LogLevel::kWarning);
  auto s = server::SkeletonLabServer::Start(o);
  if (!s.ok()) {
    ADD_FAILURE() << "server did not start: " << s.status().ToString();
    return;
  }
  server_ = std::move(s).value();
  channel_ = server_->InProcessChannel();
}

TestServer::~TestServer() {
  channel_.reset();
  server_.reset();
}

std::unique_ptr<grpc::ClientContext> As(const std::string& user) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->AddMetadata("x-skeletonlab-user", user);
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  return ctx;
}

v1::SkeletonErrorDetail DetailOf(const grpc::Status& st) {
  v1::SkeletonErrorDetail d;
  v1::RpcStatus rpc;
  if (!rpc.ParseFromString(st.error_details())) return d;
  for (const auto& any : rpc.details())
    if (any.Is<v1::SkeletonErrorDetail>()) any.UnpackTo(&d);
  return d;
}

}  // namespace skeletonlab::testing
