// A server-streaming call that runs a long job on its own thread: the job emits
// progress events as it goes and returns the final event or an error.
// Cancelling the call sets the job's cancel flag; the job decides what that
// means (the callers here commit nothing once cancelled). Revoking the
// caller's credentials while the job runs (Identity::WatchCredentials) sets
// the flag too, and the call then ends with CredentialsRevoked (UNAUTHENTICATED)
// unless the job had already succeeded: a result the job committed before it
// noticed is still delivered, as a unary call that passed its check would be.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "call_context.h"
#include "convert/convert.h"

namespace skeletonlab::server {

template <typename Event>
class StreamingJob final : public grpc::ServerWriteReactor<Event> {
 public:
  using Emit = std::function<void(Event)>;
  // job(emit, cancelled) returns the final status; on OK, its last emitted
  // event is the result.
  using Job = std::function<grpc::Status(const Emit& emit, const std::atomic<bool>& cancelled)>;

  // `user` is the caller as identified from `ctx`, empty when that failed (the
  // job then refuses the call itself).
  StreamingJob(grpc::CallbackServerContext* ctx, const Identity& identity, const char* method,
               std::string user, std::string document, Job job)
      : method_(method), user_(std::move(user)), document_(std::move(document)),
        start_(std::chrono::steady_clock::now()) {
    if (!user_.empty()) {
      std::shared_ptr<std::atomic<bool>> cancelled = cancelled_;
      StatusOr<std::unique_ptr<StreamCredentials>> c =
          StreamCredentials::Watch(identity, *ctx, user_, [cancelled] { cancelled->store(true); });
      if (c.ok()) {
        credentials_ = std::move(c).value();
      } else {
        revoked_at_start_ = true;
      }
    }
    worker_ = std::thread([this, job = std::move(job)] {
      grpc::Status st;
      try {
        st = revoked_at_start_ ? ToGrpc(CredentialsRevoked())
                               : job([this](Event e) { Push(std::move(e)); }, *cancelled_);
      } catch (const std::exception& e) {
        Log(LogLevel::kError, "unexpected exception", {{"method", method_}, {"error", e.what()}});
        st = grpc::Status(grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what());
      }
      std::lock_guard lock(mu_);
      final_ = st;
      job_done_ = true;
      Pump();
    });
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard lock(mu_);
    writing_ = false;
    if (!ok) {
      client_gone_ = true;
      *cancelled_ = true;
      queue_.clear();
    }
    Pump();
  }
  void OnCancel() override {
    client_gone_ = true;
    *cancelled_ = true;
  }
  void OnDone() override {
    if (worker_.joinable()) worker_.join();
    delete this;
  }

 private:
  void Push(Event e) {
    std::lock_guard lock(mu_);
    // Progress may be dropped under back-pressure; never the result.
    if (queue_.size() > 64) queue_.pop_front();
    queue_.push_back(std::move(e));
    Pump();
  }
  // REQUIRES: mu_ held.
  void Pump() {
    if (writing_ || finished_) return;
    if (!queue_.empty() && !client_gone_) {
      current_ = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
      this->StartWrite(&current_);
      return;
    }
    if (job_done_) {
      finished_ = true;
      grpc::Status st = final_;
      if (client_gone_ && final_.ok()) {
        st = grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
      } else if (!final_.ok() && (revoked_at_start_ || (credentials_ && credentials_->revoked()))) {
        st = ToGrpc(CredentialsRevoked());
      }
      LogCall(method_, user_, document_, st, start_);
      this->Finish(st);
    }
  }

  const char* method_;
  std::string user_, document_;
  std::chrono::steady_clock::time_point start_;
  // What the job sees: the client went away or the credentials were revoked
  // (shared with the revocation callback, which may outlive the reactor).
  const std::shared_ptr<std::atomic<bool>> cancelled_ = std::make_shared<std::atomic<bool>>(false);
  std::atomic<bool> client_gone_{false};
  std::unique_ptr<StreamCredentials> credentials_;  // null without a user
  bool revoked_at_start_ = false;
  std::mutex mu_;
  std::deque<Event> queue_;
  Event current_;
  bool writing_ = false, job_done_ = false, finished_ = false;
  grpc::Status final_;
  std::thread worker_;
};

}  // namespace skeletonlab::server
