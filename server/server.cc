#include "server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include "convert/convert.h"

namespace skeletonlab::server {

bool IsLoopback(const std::string& listen) {
  if (listen.rfind("unix:", 0) == 0) return true;
  std::string host = listen;
  std::size_t colon = listen.rfind(':');
  if (colon != std::string::npos) host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

StatusOr<std::unique_ptr<SkeletonLabServer>> SkeletonLabServer::Start(const ServerOptions& o) {
  if (!IsLoopback(o.listen) && !o.insecure)
    return Status::FailedPrecondition(
        "refusing to listen on " + o.listen +
        " without authentication: use a loopback address or a Unix socket, or pass --insecure");
  std::unique_ptr<SkeletonLabServer> s(new SkeletonLabServer());
  SKL_ASSIGN_OR_RETURN(s->store_, OpenSqliteStore(o.data_dir, o.sync));
  ServerShared shared;
  shared.store = s->store_.get();
  shared.clipboards = &s->clipboards_;
  shared.watch_queue = o.watch_queue;
  shared.max_nodes = o.max_nodes;
  shared.max_batch = o.max_batch;
  s->registry_ = std::make_unique<Registry>(shared, /*enforce_access=*/false);
  s->identity_ = std::make_unique<LocalIdentity>();
  s->env_.registry = s->registry_.get();
  s->env_.identity = s->identity_.get();
  s->env_.limits = o.limits;
  s->env_.shutting_down = &s->shutting_down_;
  s->services_.push_back(MakeDocumentService(&s->env_));
  s->services_.push_back(MakeEditService(&s->env_));
  s->services_.push_back(MakeHistoryService(&s->env_));
  s->services_.push_back(MakeCollaborationService(&s->env_));
  s->services_.push_back(MakeMeshService(&s->env_));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // One server per port: never share a port with another process.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort(o.listen, grpc::InsecureServerCredentials(), &s->port_);
  builder.SetMaxReceiveMessageSize(static_cast<int>(o.max_message_bytes));
  builder.SetMaxSendMessageSize(1 << 30);
  for (auto& svc : s->services_) builder.RegisterService(svc.get());
  s->server_ = builder.BuildAndStart();
  if (!s->server_) return Status::Unavailable("cannot listen on " + o.listen);
  s->server_->GetHealthCheckService()->SetServingStatus(true);
  int interval = o.heartbeat_seconds > 0 ? o.heartbeat_seconds : 5;
  SkeletonLabServer* raw = s.get();
  s->heartbeat_ = std::thread([raw, interval] {
    std::unique_lock lock(raw->stop_mu_);
    while (!raw->stopped_) {
      raw->stop_cv_.wait_for(lock, std::chrono::seconds(interval));
      if (raw->stopped_) break;
      lock.unlock();
      for (auto& d : raw->registry_->Loaded()) d->Heartbeat();
      lock.lock();
    }
  });
  Log(LogLevel::kInfo, "listening",
      {{"address", o.listen}, {"port", std::to_string(s->port_)}, {"data_dir", o.data_dir}});
  return s;
}

std::shared_ptr<grpc::Channel> SkeletonLabServer::InProcessChannel() {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(1 << 30);
  return server_->InProcessChannel(args);
}

void SkeletonLabServer::Shutdown(int grace_seconds) {
  {
    std::lock_guard lock(stop_mu_);
    if (stopped_ || !server_) return;
  }
  server_->GetHealthCheckService()->SetServingStatus(false);
  shutting_down_ = true;
  // Wake watchers so that their streams end.
  for (auto& d : registry_->Loaded()) d->Heartbeat();
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(grace_seconds));
  {
    std::lock_guard lock(stop_mu_);
    stopped_ = true;
  }
  stop_cv_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
  Log(LogLevel::kInfo, "stopped");
}

void SkeletonLabServer::Wait() { server_->Wait(); }

SkeletonLabServer::~SkeletonLabServer() {
  Shutdown(1);
  server_.reset();
  services_.clear();
  registry_.reset();
  store_.reset();
}

}  // namespace skeletonlab::server
