#include "watch_hub.h"

#include <algorithm>

namespace skeletonlab::server {

void Watcher::Push(EventPtr event) {
  {
    std::lock_guard lock(mu_);
    if (resync_ || closed_) return;  // a snapshot will follow anyway, or nothing
    if (queue_.size() >= capacity_) {
      queue_.clear();
      resync_ = true;
      ++overflows_;
    } else {
      queue_.push_back(std::move(event));
    }
  }
  wake_();
}

EventPtr Watcher::Pop(bool* resync) {
  std::lock_guard lock(mu_);
  *resync = resync_ && !closed_;
  resync_ = false;
  if (closed_) return nullptr;
  if (*resync) return nullptr;
  if (queue_.empty()) return nullptr;
  EventPtr e = std::move(queue_.front());
  queue_.pop_front();
  return e;
}

void Watcher::DropThrough(std::uint64_t revision) {
  std::lock_guard lock(mu_);
  std::erase_if(queue_, [&](const EventPtr& e) {
    return e->has_change() && e->change().revision() <= revision;
  });
}

std::size_t Watcher::queued() const {
  std::lock_guard lock(mu_);
  return queue_.size();
}

std::uint64_t Watcher::overflows() const {
  std::lock_guard lock(mu_);
  return overflows_;
}

void Watcher::Close() {
  {
    std::lock_guard lock(mu_);
    if (closed_) return;
    closed_ = true;
    queue_.clear();
  }
  wake_();
}

bool Watcher::closed() const {
  std::lock_guard lock(mu_);
  return closed_;
}

std::shared_ptr<Watcher> WatchHub::Add(std::string user, std::size_t capacity,
                                       std::function<void()> wake) {
  auto w = std::make_shared<Watcher>(std::move(user), capacity, std::move(wake));
  std::lock_guard lock(mu_);
  watchers_.push_back(w);
  return w;
}

void WatchHub::Remove(const std::shared_ptr<Watcher>& w) {
  std::lock_guard lock(mu_);
  std::erase(watchers_, w);
}

void WatchHub::Publish(EventPtr event) {
  std::vector<std::shared_ptr<Watcher>> targets;
  {
    std::lock_guard lock(mu_);
    targets = watchers_;
  }
  for (const auto& w : targets) w->Push(event);
}

std::size_t WatchHub::size() const {
  std::lock_guard lock(mu_);
  return watchers_.size();
}

std::vector<std::string> WatchHub::Users() const {
  std::lock_guard lock(mu_);
  std::vector<std::string> users;
  for (const auto& w : watchers_) users.push_back(w->user());
  return users;
}

void WatchHub::CloseUser(const std::string& user) {
  std::vector<std::shared_ptr<Watcher>> closing;
  {
    std::lock_guard lock(mu_);
    for (const auto& w : watchers_)
      if (w->user() == user) closing.push_back(w);
    std::erase_if(watchers_, [&](const auto& w) { return w->user() == user; });
  }
  for (const auto& w : closing) w->Close();
}

void WatchHub::CloseAll() {
  std::vector<std::shared_ptr<Watcher>> closing;
  {
    std::lock_guard lock(mu_);
    closing.swap(watchers_);
  }
  for (const auto& w : closing) w->Close();
}

}  // namespace skeletonlab::server
