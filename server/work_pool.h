// Where the server runs work off gRPC's threads.
//
// gRPC runs callback handlers on a small set of threads; a handler that blocks
// (on a document busy with a long operation, on a store read, on a large
// conversion) stalls every call queued behind it, other documents' calls and
// new connections included. So handlers that may take long hand their work to
// a WorkPool, and mutations of a document go through that document's Sequence:
// one task at a time, in order, on the pool. A document busy with a long
// operation holds one pool thread; its other mutations wait in its queue, not
// on threads, and nobody else waits at all.
//
// Thread-safety: every method is thread-safe.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace skeletonlab::server {

class WorkPool {
 public:
  // Threads start when work arrives and none is idle, up to `max_threads`
  // (then tasks queue); a thread idle for `idle` ends (down to `min_threads`).
  explicit WorkPool(std::size_t max_threads = 64, std::size_t min_threads = 2,
                    std::chrono::milliseconds idle = std::chrono::seconds(10));
  // Runs what is queued, then joins every thread.
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  void Post(std::function<void()> task);
  std::size_t threads() const;

 private:
  void Worker();

  const std::size_t max_threads_, min_threads_;
  const std::chrono::milliseconds idle_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;
  std::size_t threads_ = 0, idle_threads_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> all_;             // every thread not yet joined
  std::vector<std::thread::id> finished_;    // ended, to be joined
};

// A serial lane on a pool: tasks run one at a time, in the order posted.
// Tasks must keep the sequence's owner alive while they are queued (the
// document's tasks hold a reference to it).
class Sequence {
 public:
  explicit Sequence(WorkPool* pool) : pool_(pool) {}
  Sequence(const Sequence&) = delete;
  Sequence& operator=(const Sequence&) = delete;

  // Queues `task` after everything posted before it.
  void Post(std::function<void()> task);
  // Runs `task` on the calling thread when the sequence is idle (nothing
  // running or queued) and returns true; returns false, running nothing, when
  // it is busy. For quick work, which then pays no thread hand-off.
  bool TryRunInline(const std::function<void()>& task);
  // Tasks queued or running.
  std::size_t pending() const;

 private:
  void Drain();
  // REQUIRES: mu_ held. Starts a drain on the pool when tasks wait and none runs.
  void ScheduleLocked();

  WorkPool* const pool_;
  mutable std::mutex mu_;
  std::deque<std::function<void()>> queue_;
  bool running_ = false;
};

}  // namespace skeletonlab::server
