// Per-user clipboards, independent of documents (docs/architecture.md, "Node
// mode": paste works across documents).
//
// ClipboardStore<T> keeps one value per user; UserClipboards is the one the
// server keeps, of what the `copy` operation produced (ops::Clipboard: the
// copied subgraph and its source node). The store is a template so that it
// needs only the clipboard's type, not the operations library. Values are
// shared immutably: Get hands out a pointer the caller may keep while another
// thread replaces the user's clipboard.
//
// Thread-safety: every member is safe to call concurrently (one store serves
// every document, and documents run their commands on different threads).
// Locking: mu_ guards entries_; T's constructors and destructor never run
// while it is held (a replaced or cleared value is released after unlocking).
//
// Errors: Require returns FAILED_PRECONDITION (reason CLIPBOARD_EMPTY) when
// the user has copied nothing.
// REQUIRES: T is move-constructible.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include "skeletonlab/ops/copy.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

template <typename T>
class ClipboardStore {
 public:
  // Replaces the user's clipboard with `value`.
  void Put(std::string_view user, T value) {
    std::shared_ptr<const T> shared = std::make_shared<const T>(std::move(value));
    std::string key(user);
    std::lock_guard<std::mutex> lock(mu_);
    auto it = entries_.find(user);
    if (it == entries_.end()) {
      entries_.emplace(std::move(key), std::move(shared));
    } else {
      it->second.swap(shared);  // the old value is released after unlocking
    }
  }

  // The user's clipboard, or nullptr when they have copied nothing.
  std::shared_ptr<const T> Get(std::string_view user) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = entries_.find(user);
    return it == entries_.end() ? nullptr : it->second;
  }

  // The user's clipboard, or FAILED_PRECONDITION (CLIPBOARD_EMPTY).
  StatusOr<std::shared_ptr<const T>> Require(std::string_view user) const {
    std::shared_ptr<const T> value = Get(user);
    if (value == nullptr)
      return Status::FailedPrecondition("the clipboard of " + std::string(user) +
                                        " is empty: copy something first")
          .WithReason("CLIPBOARD_EMPTY");
    return value;
  }

  // Empties the user's clipboard; false when it was empty.
  bool Clear(std::string_view user) {
    std::shared_ptr<const T> old;  // released after unlocking
    std::lock_guard<std::mutex> lock(mu_);
    auto it = entries_.find(user);
    if (it == entries_.end()) return false;
    old = std::move(it->second);
    entries_.erase(it);
    return true;
  }

  // Number of users with a non-empty clipboard.
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mu_);
    return entries_.size();
  }

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const T>, std::less<>> entries_;  // guarded by mu_
};

// One clipboard per user, across every document.
using UserClipboards = ClipboardStore<ops::Clipboard>;

}  // namespace skeletonlab
