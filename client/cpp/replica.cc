#include "client/cpp/replica.h"

#include <random>

namespace skeletonlab::client {

Replica::Replica(std::shared_ptr<Connection> connection, std::string document, Options options)
    : connection_(std::move(connection)),
      document_(std::move(document)),
      options_(std::move(options)),
      client_(connection_) {}

Replica::~Replica() { Stop(); }

void Replica::Start() {
  if (started_.exchange(true)) return;
  thread_ = std::thread([this] { Run(); });
}

void Replica::Stop() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
    if (stream_) stream_->Cancel();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::uint64_t Replica::revision() const {
  std::lock_guard lock(mu_);
  return state_.data().revision;
}

bool Replica::synced() const {
  std::lock_guard lock(mu_);
  return state_.data().has_snapshot;
}

bool Replica::connected() const {
  std::lock_guard lock(mu_);
  return connected_;
}

std::optional<Error> Replica::error() const {
  std::lock_guard lock(mu_);
  return error_;
}

Replica::Stats Replica::stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

bool Replica::WaitForRevision(std::uint64_t revision, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mu_);
  auto reached = [&] { return delivered_synced_ && delivered_revision_ >= revision; };
  return cv_.wait_for(lock, timeout, [&] { return finished_ || reached(); }) && reached();
}

ReplicaData Replica::Copy() const {
  std::lock_guard lock(mu_);
  return state_.data();
}

std::vector<ReplicaEvent> Replica::PollEvents() {
  std::lock_guard lock(queue_mu_);
  std::vector<ReplicaEvent> out(std::make_move_iterator(queue_.begin()),
                                std::make_move_iterator(queue_.end()));
  queue_.clear();
  return out;
}

void Replica::Deliver(std::vector<ReplicaEvent>& events) {
  if (events.empty()) return;
  if (options_.queue_events) {
    std::lock_guard lock(queue_mu_);
    for (const ReplicaEvent& e : events) queue_.push_back(e);
    if (queue_.size() > options_.max_queued_events) {
      // Too far behind: drop the oldest and tell the reader to re-read.
      while (queue_.size() >= options_.max_queued_events) queue_.pop_front();
      ReplicaEvent reread;
      reread.kind = ReplicaEvent::Kind::kSnapshot;
      reread.resync = true;
      {
        std::lock_guard state_lock(mu_);
        reread.revision = state_.data().revision;
      }
      queue_.push_back(std::move(reread));
    }
  }
  if (options_.on_event)
    for (const ReplicaEvent& e : events) options_.on_event(e);
  events.clear();
}

bool Replica::Sleep(std::chrono::milliseconds d) {
  std::unique_lock lock(mu_);
  return !cv_.wait_for(lock, d, [&] { return stopping_; });
}

void Replica::Run() {
  std::mt19937_64 rng(std::random_device{}());
  std::chrono::milliseconds backoff = options_.initial_backoff;
  bool first_stream = true;
  bool announced_down = false;
  int quick_resubscribes = 0;  // in a row, without an applied event
  std::vector<ReplicaEvent> events;
  for (;;) {
    v1::WatchRequest req;
    req.set_id(document_);
    {
      std::lock_guard lock(mu_);
      if (stopping_) break;
      req.set_from_revision(state_.ResumeRevision());
      if (!first_stream) ++stats_.reconnects;
    }
    first_stream = false;
    std::unique_ptr<WatchStream> stream = client_.Watch(req);
    {
      std::lock_guard lock(mu_);
      if (stopping_) {
        stream->Cancel();
      }
      stream_ = stream.get();
    }
    bool resubscribe = false;  // immediately, without backoff
    v1::WatchEvent event;
    while (stream->Read(&event)) {
      bool just_connected = false;
      ReplicaState::Outcome outcome;
      {
        std::lock_guard lock(mu_);
        if (!connected_) just_connected = connected_ = true;
        outcome = state_.Feed(event, &events);
        switch (outcome) {
          case ReplicaState::Outcome::kApplied:
            if (event.has_snapshot()) ++stats_.snapshots;
            if (event.has_change()) ++stats_.changes;
            break;
          case ReplicaState::Outcome::kGap:
            ++stats_.gaps;
            break;
          case ReplicaState::Outcome::kInconsistent:
            ++stats_.inconsistent;
            state_.Invalidate();
            break;
          case ReplicaState::Outcome::kIgnored:
            break;
        }
      }
      if (outcome == ReplicaState::Outcome::kApplied) quick_resubscribes = 0;
      if (just_connected) {
        backoff = options_.initial_backoff;
        announced_down = false;
        ReplicaEvent c;
        c.kind = ReplicaEvent::Kind::kConnection;
        c.connected = true;
        c.revision = revision();
        events.insert(events.begin(), std::move(c));
      }
      Deliver(events);
      {
        std::lock_guard lock(mu_);
        delivered_revision_ = state_.data().revision;
        delivered_synced_ = state_.data().has_snapshot;
      }
      cv_.notify_all();
      if (outcome == ReplicaState::Outcome::kGap ||
          outcome == ReplicaState::Outcome::kInconsistent) {
        resubscribe = true;
        stream->Cancel();
        while (stream->Read(&event)) {
        }
        break;
      }
    }
    Result<void> end = stream->Finish();
    bool stopping;
    {
      std::lock_guard lock(mu_);
      stream_ = nullptr;
      stopping = stopping_;
      if (!resubscribe) connected_ = false;
    }
    stream.reset();
    if (stopping) break;
    // A gap is repaired at once; a server that keeps sending gaps gets the
    // backoff like a broken stream.
    if (resubscribe && ++quick_resubscribes <= 3) continue;
    grpc::StatusCode code = end.ok() ? grpc::StatusCode::OK : end.error().code;
    if (code == grpc::StatusCode::NOT_FOUND || code == grpc::StatusCode::PERMISSION_DENIED ||
        code == grpc::StatusCode::UNAUTHENTICATED || code == grpc::StatusCode::INVALID_ARGUMENT) {
      {
        std::lock_guard lock(mu_);
        error_ = end.error();
      }
      ReplicaEvent c;
      c.kind = ReplicaEvent::Kind::kConnection;
      c.connected = false;
      c.message = end.error().ToString();
      events.push_back(std::move(c));
      Deliver(events);
      break;
    }
    if (!announced_down && !resubscribe) {
      announced_down = true;
      ReplicaEvent c;
      c.kind = ReplicaEvent::Kind::kConnection;
      c.connected = false;
      c.message = end.ok() ? "the server ended the change feed" : end.error().ToString();
      events.push_back(std::move(c));
      Deliver(events);
    }
    std::uniform_int_distribution<long long> jitter(0, backoff.count() / 2);
    if (!Sleep(backoff + std::chrono::milliseconds(jitter(rng)))) break;
    backoff = std::min(options_.max_backoff, backoff * 2);
  }
  {
    std::lock_guard lock(mu_);
    finished_ = true;
    connected_ = false;
  }
  cv_.notify_all();
}

}  // namespace skeletonlab::client
