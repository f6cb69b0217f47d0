// Replica: a live copy of one document, kept current by the change feed.
//
//   Replica::Options o;
//   o.on_event = [](const ReplicaEvent& e) { ... };  // on the replica's thread
//   Replica replica(connection, "k3x9q2ab", o);
//   replica.Start();
//   replica.WaitForRevision(12, std::chrono::seconds(5));
//   replica.Read([](const ReplicaData& d) { draw(d.nodes, d.adjacency); });
//
// A thread reads DocumentService.Watch. The first event is a snapshot; then
// changes are applied in revision order. A change whose revision is not
// last + 1 (a gap) makes the replica resubscribe from its last revision,
// which gives it the missed changes or a fresh snapshot. When the stream
// breaks (server restart, network), it reconnects with exponential backoff
// (Options::initial_backoff doubling up to max_backoff, with jitter) and
// resumes from its last revision. NOT_FOUND, PERMISSION_DENIED,
// UNAUTHENTICATED and INVALID_ARGUMENT end it for good: error() says why.
//
// Events: every change to the replica is reported as a ReplicaEvent
// (replica_state.h) to Options::on_event, called on the replica's thread after
// the data is updated and without any lock held (it may call Read(), not
// Stop()), and, with Options::queue_events, to a queue drained by
// PollEvents() (for a UI timer). A full queue drops its oldest events and
// then queues a kSnapshot event, telling the reader to re-read everything.
//
// Thread-safety: every method is thread-safe. Stop() and the destructor wait
// for the thread; they must not be called from on_event.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "client/cpp/client.h"
#include "client/cpp/replica_state.h"

namespace skeletonlab::client {

class Replica {
 public:
  struct Options {
    std::function<void(const ReplicaEvent&)> on_event;
    bool queue_events = false;
    std::size_t max_queued_events = 100'000;
    std::chrono::milliseconds initial_backoff{100};
    std::chrono::milliseconds max_backoff{5'000};
  };

  struct Stats {
    std::uint64_t snapshots = 0;    // snapshots received (initial and resync)
    std::uint64_t changes = 0;      // changes applied
    std::uint64_t gaps = 0;         // gaps detected (each led to a resubscription)
    std::uint64_t reconnects = 0;   // streams opened after the first
    std::uint64_t inconsistent = 0; // deltas that did not fit (fresh snapshot asked)
  };

  Replica(std::shared_ptr<Connection> connection, std::string document, Options options);
  Replica(std::shared_ptr<Connection> connection, std::string document)
      : Replica(std::move(connection), std::move(document), Options()) {}
  ~Replica();
  Replica(const Replica&) = delete;
  Replica& operator=(const Replica&) = delete;

  // Starts the thread (once).
  void Start();
  // Ends the stream and joins the thread. Idempotent.
  void Stop();

  const std::string& document() const { return document_; }
  // The last applied revision; 0 before the first snapshot.
  std::uint64_t revision() const;
  bool synced() const;     // a snapshot has arrived
  bool connected() const;  // the stream is open and has delivered an event
  // Set when the replica stopped for good (document gone, access refused).
  std::optional<Error> error() const;
  Stats stats() const;

  // Waits until the replica holds a snapshot and its revision is at least
  // `revision`, and the events up to there have been delivered (on_event
  // called, queued). False on timeout or when the replica stopped.
  bool WaitForRevision(std::uint64_t revision, std::chrono::milliseconds timeout) const;

  // Calls f(const ReplicaData&) under the replica's lock: keep it short.
  template <typename F>
  void Read(F&& f) const {
    std::lock_guard lock(mu_);
    f(state_.data());
  }
  // A copy of the data.
  ReplicaData Copy() const;

  // The queued events, oldest first (with Options::queue_events).
  std::vector<ReplicaEvent> PollEvents();

 private:
  void Run();
  void Deliver(std::vector<ReplicaEvent>& events);
  // Sleeps up to `d` unless stopping; false when stopping.
  bool Sleep(std::chrono::milliseconds d);

  const std::shared_ptr<Connection> connection_;
  const std::string document_;
  const Options options_;
  Client client_;

  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  ReplicaState state_;
  bool connected_ = false;
  bool stopping_ = false;
  bool finished_ = false;
  std::optional<Error> error_;
  Stats stats_;
  // The revision whose events have been delivered (0 and false before the
  // first snapshot's).
  std::uint64_t delivered_revision_ = 0;
  bool delivered_synced_ = false;
  WatchStream* stream_ = nullptr;  // the open stream, for Stop()

  std::mutex queue_mu_;
  std::deque<ReplicaEvent> queue_;

  std::thread thread_;
  std::atomic<bool> started_{false};
};

}  // namespace skeletonlab::client
