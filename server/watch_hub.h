// WatchHub: fan-out of a document's events to its watchers.
//
// Each watcher has a bounded queue. Publishing is O(watchers) with one short
// critical section per watcher and never waits for a watcher: when a queue is
// full it is dropped and the watcher is marked for a resync (it will be sent a
// fresh snapshot by its own stream, not by the writer). A stalled watcher
// therefore never slows a writer.
//
// Thread-safety: all methods are thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "skeletonlab/v1/documents.pb.h"

namespace skeletonlab::server {

using EventPtr = std::shared_ptr<const ::skeletonlab::v1::WatchEvent>;

class Watcher {
 public:
  Watcher(std::string user, std::size_t capacity, std::function<void()> wake)
      : user_(std::move(user)), capacity_(capacity), wake_(std::move(wake)) {}

  const std::string& user() const { return user_; }

  // Called by the hub. Never blocks on the consumer.
  void Push(EventPtr event);

  // Called by the watcher's stream: the next event to send, or nullptr when the
  // queue is empty. Sets *resync when the queue overflowed since the last call
  // (the caller then sends a snapshot; queued events are already dropped).
  EventPtr Pop(bool* resync);
  // Drops queued changes at or below `revision` (already in a snapshot).
  void DropThrough(std::uint64_t revision);
  std::size_t queued() const;
  std::uint64_t overflows() const;
  // Ends the watch: the stream sees closed() and finishes (the user lost
  // access, or the document was deleted). Wakes the stream.
  void Close();
  bool closed() const;

 private:
  const std::string user_;
  const std::size_t capacity_;
  const std::function<void()> wake_;
  mutable std::mutex mu_;
  std::deque<EventPtr> queue_;
  bool resync_ = false;
  bool closed_ = false;
  std::uint64_t overflows_ = 0;
};

class WatchHub {
 public:
  std::shared_ptr<Watcher> Add(std::string user, std::size_t capacity, std::function<void()> wake);
  void Remove(const std::shared_ptr<Watcher>& w);
  void Publish(EventPtr event);
  std::size_t size() const;
  // The users watching, one entry per stream.
  std::vector<std::string> Users() const;
  // Closes (Watcher::Close) the watchers of `user`, or every watcher, and
  // removes them from the hub.
  void CloseUser(const std::string& user);
  void CloseAll();

 private:
  mutable std::mutex mu_;
  std::vector<std::shared_ptr<Watcher>> watchers_;
};

}  // namespace skeletonlab::server
