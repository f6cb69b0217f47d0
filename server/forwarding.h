// Calls forwarded between server instances that share a store
// (docs/instances.md). Any instance takes any call; a call for a document
// whose lease another instance holds is sent on to that instance, with the
// caller's metadata (credentials included: every instance checks them against
// the same auth file) and deadline, and its answer, status and error details
// come back unchanged. Unary calls and server streams alike.
//
// A forwarded call carries x-skeletonlab-hops; an instance forwards a call at
// most kMaxHops times in all, so that two instances that disagree for a
// moment about who holds a document never pass a call back and forth.
#pragma once

#include <google/protobuf/message.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace skeletonlab::server {

constexpr int kMaxHops = 2;

// How many times the call was forwarded before it arrived here.
int Hops(const grpc::ServerContextBase& ctx);

// "/skeletonlab.v1.EditService/ApplyCommands" for "ApplyCommands": the full
// name of a method of the server's services, from the generated descriptors.
// Empty when no service has it.
std::string MethodPath(const std::string& method);

// A call's request or response as the bytes gRPC sends, and back.
grpc::ByteBuffer ToByteBuffer(const google::protobuf::Message& message);
bool FromByteBuffer(const grpc::ByteBuffer& buffer, google::protobuf::Message* message);

class Forwarder {
 public:
  // `credentials`: how this instance reaches the others (TLS when it serves
  // TLS itself).
  explicit Forwarder(std::shared_ptr<grpc::ChannelCredentials> credentials);

  // This instance itself, in process: streams that arrive before their
  // document's lease is known here go through it once the lease is taken.
  void SetSelf(std::shared_ptr<grpc::Channel> self);

  // The channel to the instance at `address` (kept: one per address), or to
  // this instance when `address` is empty.
  std::shared_ptr<grpc::Channel> ChannelTo(const std::string& address);

  // Prepares the client side of a forwarded call: the caller's metadata, one
  // hop more, the caller's deadline.
  static void PrepareContext(const grpc::ServerContextBase& from, grpc::ClientContext* to);

  // Sends the unary call on to `address` and calls `done` with the holder's
  // status once `response` holds its answer.
  void Unary(const grpc::CallbackServerContext& ctx, const std::string& address,
             const std::string& method_path, const google::protobuf::Message& request,
             google::protobuf::Message* response, std::function<void(grpc::Status)> done);

  // Streams piped to another instance, by document: when this instance takes
  // the document over, each one's `on_taken` runs (it ends the stream, which
  // its client resumes here). `on_taken` runs under this object's lock: it
  // must be quick and must not call back in. Returns the stream's key.
  std::uint64_t AddStream(const std::string& document, std::function<void()> on_taken);
  void RemoveStream(const std::string& document, std::uint64_t key);
  // The registry took the document's lease from another instance.
  void DocumentTaken(const std::string& document);

 private:
  std::shared_ptr<grpc::ChannelCredentials> credentials_;
  std::mutex mu_;
  std::shared_ptr<grpc::Channel> self_;
  std::map<std::string, std::shared_ptr<grpc::Channel>> channels_;
  std::uint64_t next_stream_ = 0;
  std::map<std::string, std::map<std::uint64_t, std::function<void()>>> streams_;
};

}  // namespace skeletonlab::server
