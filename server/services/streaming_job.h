// A server-streaming call that runs a long job on its own thread: the job emits
// progress events as it goes and returns the final event or an error.
// Cancelling the call sets the job's cancel flag; the job decides what that
// means (the callers here commit nothing once cancelled).
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "call_context.h"

namespace skeletonlab::server {

template <typename Event>
class StreamingJob final : public grpc::ServerWriteReactor<Event> {
 public:
  using Emit = std::function<void(Event)>;
  // job(emit, cancelled) returns the final status; on OK, its last emitted
  // event is the result.
  using Job = std::function<grpc::Status(const Emit& emit, const std::atomic<bool>& cancelled)>;

  StreamingJob(const char* method, std::string user, std::string document, Job job)
      : method_(method), user_(std::move(user)), document_(std::move(document)),
        start_(std::chrono::steady_clock::now()) {
    worker_ = std::thread([this, job = std::move(job)] {
      grpc::Status st;
      try {
        st = job([this](Event e) { Push(std::move(e)); }, cancelled_);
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
      cancelled_ = true;
      queue_.clear();
    }
    Pump();
  }
  void OnCancel() override { cancelled_ = true; }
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
    if (!queue_.empty() && !cancelled_) {
      current_ = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
      this->StartWrite(&current_);
      return;
    }
    if (job_done_) {
      finished_ = true;
      grpc::Status st = cancelled_ && final_.ok()
                            ? grpc::Status(grpc::StatusCode::CANCELLED, "cancelled")
                            : final_;
      LogCall(method_, user_, document_, st, start_);
      this->Finish(st);
    }
  }

  const char* method_;
  std::string user_, document_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> cancelled_{false};
  std::mutex mu_;
  std::deque<Event> queue_;
  Event current_;
  bool writing_ = false, job_done_ = false, finished_ = false;
  grpc::Status final_;
  std::thread worker_;
};

}  // namespace skeletonlab::server
