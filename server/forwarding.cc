#include "forwarding.h"

#include <google/protobuf/descriptor.h>

#include <vector>

#include "skeletonlab/v1/collaboration.grpc.pb.h"
#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/editing.grpc.pb.h"
#include "skeletonlab/v1/history.grpc.pb.h"
#include "skeletonlab/v1/meshes.grpc.pb.h"

namespace skeletonlab::server {

namespace {

constexpr char kHopsKey[] = "x-skeletonlab-hops";

// Metadata gRPC itself sets on every call; never copied.
bool Reserved(const std::string& key) {
  return key.empty() || key[0] == ':' || key.rfind("grpc-", 0) == 0 || key == "user-agent" ||
         key == "content-type" || key == "te" || key == kHopsKey;
}

}  // namespace

int Hops(const grpc::ServerContextBase& ctx) {
  const auto& md = ctx.client_metadata();
  auto it = md.find(kHopsKey);
  if (it == md.end()) return 0;
  int hops = 0;
  for (char c : std::string(it->second.data(), it->second.size())) {
    if (c < '0' || c > '9') return kMaxHops;  // unreadable: forward no further
    hops = std::min(hops * 10 + (c - '0'), 1000);
  }
  return hops;
}

std::string MethodPath(const std::string& method) {
  static const std::map<std::string, std::string> paths = [] {
    std::map<std::string, std::string> out;
    const auto* pool = google::protobuf::DescriptorPool::generated_pool();
    for (const char* service :
         {v1::DocumentService::service_full_name(), v1::EditService::service_full_name(),
          v1::HistoryService::service_full_name(), v1::CollaborationService::service_full_name(),
          v1::MeshService::service_full_name()}) {
      const google::protobuf::ServiceDescriptor* d = pool->FindServiceByName(service);
      if (d == nullptr) continue;
      for (int i = 0; i < d->method_count(); ++i)
        out.emplace(d->method(i)->name(), "/" + d->full_name() + "/" + d->method(i)->name());
    }
    return out;
  }();
  auto it = paths.find(method);
  return it == paths.end() ? std::string() : it->second;
}

grpc::ByteBuffer ToByteBuffer(const google::protobuf::Message& message) {
  std::string bytes = message.SerializeAsString();
  grpc::Slice slice(std::move(bytes));
  return grpc::ByteBuffer(&slice, 1);
}

bool FromByteBuffer(const grpc::ByteBuffer& buffer, google::protobuf::Message* message) {
  std::vector<grpc::Slice> slices;
  if (!buffer.Dump(&slices).ok()) return false;
  if (slices.size() == 1)
    return message->ParseFromArray(slices[0].begin(), static_cast<int>(slices[0].size()));
  std::string bytes;
  bytes.reserve(buffer.Length());
  for (const grpc::Slice& s : slices)
    bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return message->ParseFromString(bytes);
}

Forwarder::Forwarder(std::shared_ptr<grpc::ChannelCredentials> credentials)
    : credentials_(std::move(credentials)) {}

void Forwarder::SetSelf(std::shared_ptr<grpc::Channel> self) {
  std::lock_guard lock(mu_);
  self_ = std::move(self);
}

std::shared_ptr<grpc::Channel> Forwarder::ChannelTo(const std::string& address) {
  std::lock_guard lock(mu_);
  if (address.empty()) return self_;
  auto& channel = channels_[address];
  if (!channel) {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    args.SetMaxSendMessageSize(-1);
    // A holder that went away is noticed quickly, and tried again soon.
    args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
    args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
    args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 10000);
    args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 5000);
    channel = grpc::CreateCustomChannel(address, credentials_, args);
  }
  return channel;
}

void Forwarder::PrepareContext(const grpc::ServerContextBase& from, grpc::ClientContext* to) {
  for (const auto& [key, value] : from.client_metadata()) {
    std::string k(key.data(), key.size());
    if (Reserved(k)) continue;
    to->AddMetadata(k, std::string(value.data(), value.size()));
  }
  to->AddMetadata(kHopsKey, std::to_string(Hops(from) + 1));
  to->set_deadline(from.deadline());
}

void Forwarder::Unary(const grpc::CallbackServerContext& ctx, const std::string& address,
                      const std::string& method_path, const google::protobuf::Message& request,
                      google::protobuf::Message* response,
                      std::function<void(grpc::Status)> done) {
  std::shared_ptr<grpc::Channel> channel = ChannelTo(address);
  if (!channel || method_path.empty()) {
    done(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      "this call cannot be sent on to the server instance at " + address));
    return;
  }
  struct Call {
    grpc::ClientContext context;
    grpc::ByteBuffer request, response;
    grpc::GenericStub stub;
    explicit Call(std::shared_ptr<grpc::Channel> c) : stub(std::move(c)) {}
  };
  auto call = std::make_shared<Call>(channel);
  PrepareContext(ctx, &call->context);
  call->request = ToByteBuffer(request);
  call->stub.UnaryCall(&call->context, method_path, grpc::StubOptions(), &call->request,
                       &call->response,
                       [call, response, done = std::move(done), address](grpc::Status st) {
                         if (st.ok() && !FromByteBuffer(call->response, response))
                           st = grpc::Status(grpc::StatusCode::INTERNAL,
                                             "the server instance at " + address +
                                                 " sent an unreadable answer");
                         done(st);
                       });
}

std::uint64_t Forwarder::AddStream(const std::string& document, std::function<void()> on_taken) {
  std::lock_guard lock(mu_);
  std::uint64_t key = ++next_stream_;
  streams_[document].emplace(key, std::move(on_taken));
  return key;
}

void Forwarder::RemoveStream(const std::string& document, std::uint64_t key) {
  std::lock_guard lock(mu_);
  auto it = streams_.find(document);
  if (it == streams_.end()) return;
  it->second.erase(key);
  if (it->second.empty()) streams_.erase(it);
}

void Forwarder::DocumentTaken(const std::string& document) {
  std::lock_guard lock(mu_);
  auto it = streams_.find(document);
  if (it == streams_.end()) return;
  for (auto& [key, on_taken] : it->second) on_taken();
}

}  // namespace skeletonlab::server
