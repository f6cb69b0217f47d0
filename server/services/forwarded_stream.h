// A server-streaming call (Watch, ExportDocument, ApplyCommandsWithProgress)
// for a document this instance does not hold with a trusted lease: placed on
// the pool (which may read the store), then sent on, as bytes, to the holder,
// or, when the lease could be taken here, to this instance itself in process,
// where it is served like any other. Every message, the final status and its
// details come back unchanged; the caller's cancellation reaches the holder.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "convert/convert.h"
#include "forwarding.h"
#include "services/services.h"

namespace skeletonlab::server {

template <typename Response>
class ForwardedStream final : public grpc::ServerWriteReactor<Response> {
 public:
  // nullptr when the call is to be served here as it is: no shared store, the
  // document held here with a trusted lease, or the call forwarded too often
  // already (it is then served here, and refused if the document is held
  // elsewhere).
  static ForwardedStream* IfNotHeld(grpc::CallbackServerContext* ctx, ServiceEnv* env,
                                    const char* method, const std::string& document,
                                    const google::protobuf::Message& request) {
    if (env->forwarder == nullptr || env->registry->IsLoaded(document) ||
        Hops(*ctx) >= kMaxHops)
      return nullptr;
    return new ForwardedStream(ctx, env, method, document, request);
  }

  void OnWriteDone(bool ok) override {
    std::unique_lock lock(mu_);
    writing_ = false;
    if (!ok || done_status_) {
      // The caller went away (so does the call to the holder), or the stream
      // is over: no more reads.
      if (!ok) client_.context.TryCancel();
      if (done_status_) FinishLocked(*done_status_);
      lock.unlock();
      DropHold();
      return;
    }
    lock.unlock();
    // The hold keeps the call to the holder alive until this read is started.
    client_.StartRead(&client_.in);
  }

  void OnCancel() override { client_.context.TryCancel(); }

  void OnDone() override {
    bool last;
    {
      std::lock_guard lock(mu_);
      server_done_ = true;
      last = !client_started_ || client_done_;
    }
    if (last) delete this;
  }

 private:
  // The call to the holder.
  struct Client final : public grpc::ClientBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
    ForwardedStream* owner = nullptr;
    grpc::ClientContext context;
    grpc::ByteBuffer request, in;
    void OnReadDone(bool ok) override { owner->FromHolder(ok); }
    void OnDone(const grpc::Status& st) override { owner->HolderDone(st); }
  };

  ForwardedStream(grpc::CallbackServerContext* ctx, ServiceEnv* env, const char* method,
                  std::string document, const google::protobuf::Message& request)
      : env_(env), method_(method), document_(std::move(document)) {
    client_.owner = this;
    client_.request = ToByteBuffer(request);
    Forwarder::PrepareContext(*ctx, &client_.context);
    // Placing may read the store: on the pool, never on gRPC's thread.
    env_->pool->Post([this] { Start(); });
  }

  void Start() {
    StatusOr<Placement> where = env_->registry->Place(document_, /*load=*/true);
    std::string path = MethodPath(method_);
    std::lock_guard lock(mu_);
    if (!where.ok()) {
      FinishLocked(ToGrpc(where.status()));
      return;
    }
    std::shared_ptr<grpc::Channel> channel =
        env_->forwarder->ChannelTo(where->local ? std::string() : where->address);
    if (!channel || path.empty()) {
      FinishLocked(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                                "this call cannot be sent on to the instance holding document " +
                                    document_));
      return;
    }
    if (!where->local) {
      // Taken over here later (its holder paused or cut off): the stream
      // ends, and its client resumes it here.
      stream_key_ = env_->forwarder->AddStream(document_, [this] {
        moved_ = true;
        client_.context.TryCancel();
      });
    }
    stub_ = std::make_unique<grpc::GenericStub>(channel);
    stub_->PrepareBidiStreamingCall(&client_.context, path, grpc::StubOptions(), &client_);
    client_started_ = true;
    // Reads are started from the caller's side too (OnWriteDone): the hold
    // keeps the call to the holder from completing before the last of them.
    client_.AddHold();
    client_.StartWriteLast(&client_.request, grpc::WriteOptions());
    client_.StartRead(&client_.in);
    client_.StartCall();
  }

  // A message from the holder: written to the caller, and the next one read
  // once it went out.
  void FromHolder(bool ok) {
    {
      std::lock_guard lock(mu_);
      if (ok && !finished_) {
        if (FromByteBuffer(client_.in, &out_)) {
          writing_ = true;
          this->StartWrite(&out_);
          return;  // OnWriteDone reads the next one
        }
        client_.context.TryCancel();
        done_status_ = grpc::Status(grpc::StatusCode::INTERNAL,
                                    "the instance holding document " + document_ +
                                        " sent an unreadable message");
      }
    }
    // The stream ended (HolderDone follows), or it is given up: no more reads.
    DropHold();
  }

  // Removes the hold once (outside mu_: it may complete the call at once).
  void DropHold() {
    if (!hold_dropped_.exchange(true)) client_.RemoveHold();
  }

  void HolderDone(const grpc::Status& st) {
    if (stream_key_ != 0) env_->forwarder->RemoveStream(document_, stream_key_);
    bool last;
    {
      std::lock_guard lock(mu_);
      client_done_ = true;
      if (!done_status_)
        done_status_ = moved_ ? ToGrpc(Status::Unavailable("document " + document_ +
                                                           " moved to this server instance; call "
                                                           "again to resume (an edit with the "
                                                           "same request id)")
                                           .WithReason("LEASE_LOST"))
                              : st;
      if (!writing_) FinishLocked(*done_status_);
      last = server_done_;
    }
    if (last) delete this;
  }

  // REQUIRES: mu_ held.
  void FinishLocked(const grpc::Status& st) {
    if (finished_) return;
    finished_ = true;
    this->Finish(st);
  }

  ServiceEnv* env_;
  const char* method_;
  std::string document_;
  Client client_;
  std::unique_ptr<grpc::GenericStub> stub_;
  Response out_;
  std::mutex mu_;
  std::optional<grpc::Status> done_status_;
  std::uint64_t stream_key_ = 0;  // in the forwarder's streams (remote only)
  std::atomic<bool> moved_{false};
  std::atomic<bool> hold_dropped_{false};
  bool writing_ = false;
  bool finished_ = false;
  bool client_started_ = false;
  bool client_done_ = false;
  bool server_done_ = false;
};

}  // namespace skeletonlab::server
