// Interrupting long computations: cancellation, deadlines, shutdown and CPU
// budgets.
//
// A caller that runs a long computation (the server, for every command it
// executes) installs an InterruptScope on its thread with a check function.
// The core's long loops (per node, per branch, per iteration, per mesh query)
// call PollInterrupt(); every kPollStride calls it runs the check, and when the
// check returns a non-OK status it throws Interrupted carrying that status.
// Operations are pure functions from a skeleton to an edit, so unwinding from
// anywhere inside one loses nothing and changes nothing. RunCommand (batch.h)
// catches Interrupted and returns its status: the exception never leaves the
// core's command runner, and core functions keep returning Status.
//
// Cost: without a scope a poll is one thread-local load and a branch; with one,
// a counter increment, and the check once per kPollStride polls. Loops poll
// about every microsecond of work or more, so the check runs well within every
// 100 ms of work.
//
// Thread-safety: scopes are per thread; the check may read atomics set by other
// threads (a client gone, a shutdown).
#pragma once

#include <cstdint>
#include <functional>

#include "skeletonlab/status.h"

namespace skeletonlab {

// Thrown by PollInterrupt when the scope's check says stop.
struct Interrupted {
  Status status;
};

class InterruptScope {
 public:
  // Installs `check` for the current thread until the scope ends (scopes nest:
  // the innermost one is checked). `check` returns OK to go on, or the status
  // the computation ends with (CANCELLED, DEADLINE_EXCEEDED, UNAVAILABLE,
  // RESOURCE_EXHAUSTED ...).
  explicit InterruptScope(std::function<Status()> check);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  // Runs the check now; throws Interrupted when it fails.
  void Check();

  std::uint32_t polls_ = 0;

 private:
  std::function<Status()> check_;
  InterruptScope* outer_;
};

namespace internal {
extern thread_local InterruptScope* current_interrupt_scope;
}  // namespace internal

inline constexpr std::uint32_t kPollStride = 256;

// A polling point for long loops: throws Interrupted when the thread's scope
// says stop (checked every kPollStride polls). No-op without a scope.
inline void PollInterrupt() {
  InterruptScope* s = internal::current_interrupt_scope;
  if (s == nullptr) return;
  if (++s->polls_ % kPollStride != 0) return;
  s->Check();
}

// The same, checked at every call: for loops whose iterations are long
// (an iteration over every node, a mesh extraction step).
inline void PollInterruptNow() {
  if (InterruptScope* s = internal::current_interrupt_scope) s->Check();
}

}  // namespace skeletonlab
