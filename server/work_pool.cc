#include "work_pool.h"

#include "log.h"

namespace skeletonlab::server {

WorkPool::WorkPool(std::size_t max_threads, std::size_t min_threads,
                   std::chrono::milliseconds idle)
    : max_threads_(max_threads < 1 ? 1 : max_threads),
      min_threads_(min_threads),
      idle_(idle) {}

WorkPool::~WorkPool() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  // Workers finish the queue, then end; none starts any more.
  std::vector<std::thread> all;
  {
    std::lock_guard lock(mu_);
    all = std::move(all_);
  }
  for (std::thread& t : all)
    if (t.joinable()) t.join();
}

void WorkPool::Post(std::function<void()> task) {
  std::lock_guard lock(mu_);
  queue_.push_back(std::move(task));
  if (idle_threads_ >= queue_.size() || threads_ >= max_threads_) {
    cv_.notify_one();
    return;
  }
  ++threads_;
  // Threads that ended (idle too long) are joined here: they have released the
  // lock for good, so joining under it is safe.
  for (std::thread::id id : finished_) {
    for (auto it = all_.begin(); it != all_.end(); ++it) {
      if (it->get_id() == id) {
        it->join();
        all_.erase(it);
        break;
      }
    }
  }
  finished_.clear();
  all_.emplace_back([this] { Worker(); });
}

std::size_t WorkPool::threads() const {
  std::lock_guard lock(mu_);
  return threads_;
}

void WorkPool::Worker() {
  std::unique_lock lock(mu_);
  for (;;) {
    if (queue_.empty()) {
      if (stopping_) break;
      ++idle_threads_;
      bool woken = cv_.wait_for(lock, idle_, [this] { return stopping_ || !queue_.empty(); });
      --idle_threads_;
      if (!woken && threads_ > min_threads_) break;  // idle too long
      continue;
    }
    std::function<void()> task = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    try {
      task();
    } catch (const std::exception& e) {
      Log(LogLevel::kError, "unexpected exception in a pool task", {{"error", e.what()}});
    } catch (...) {
      Log(LogLevel::kError, "unexpected exception in a pool task", {});
    }
    task = nullptr;  // release captures before waiting again
    lock.lock();
  }
  --threads_;
  finished_.push_back(std::this_thread::get_id());
}

void Sequence::Post(std::function<void()> task) {
  std::lock_guard lock(mu_);
  queue_.push_back(std::move(task));
  ScheduleLocked();
}

void Sequence::ScheduleLocked() {
  if (running_ || queue_.empty()) return;
  running_ = true;
  pool_->Post([this] { Drain(); });
}

bool Sequence::TryRunInline(const std::function<void()>& task) {
  {
    std::lock_guard lock(mu_);
    if (running_ || !queue_.empty()) return false;
    running_ = true;
  }
  task();
  std::lock_guard lock(mu_);
  running_ = false;
  ScheduleLocked();
  return true;
}

std::size_t Sequence::pending() const {
  std::lock_guard lock(mu_);
  return queue_.size() + (running_ ? 1 : 0);
}

void Sequence::Drain() {
  // Runs what is queued, up to 64 tasks or 5 ms, then gives the thread back to
  // the pool so that a document with a long queue does not keep it from other
  // documents' work; several tasks per turn save a hand-off per task when
  // calls on one document come in bursts.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(5);
  std::function<void()> task;
  for (int n = 0;; ++n) {
    {
      std::lock_guard lock(mu_);
      if (n > 0 && (queue_.empty() || n == 64 || std::chrono::steady_clock::now() > until)) {
        running_ = false;
        ScheduleLocked();
        break;
      }
      // Replacing the task run before is safe here: the next one keeps the
      // sequence's owner alive (every task holds a reference to it).
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    task();
  }
  // `task` goes last, after the last use of `this`: it may hold the last
  // reference to the sequence's owner.
}

}  // namespace skeletonlab::server
