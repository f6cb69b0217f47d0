// Progress of long computations, reported from inside the core.
//
// Like interruption (interrupt.h), progress is a thread's concern: a caller
// that runs a long computation (the server, for a command of a progress
// stream) installs a ProgressScope with a sink; the core's long loops call
// ReportProgress with the fraction done and a short message. Without a scope
// a report is one thread-local load and a branch, so loops may report often;
// the sink decides how often it passes reports on.
//
// Thread-safety: scopes are per thread.
#pragma once

#include <functional>
#include <string>

namespace skeletonlab {

class ProgressScope {
 public:
  // `sink` gets (fraction in [0, 1], message) on the thread that reports.
  // Scopes nest: the innermost one gets the reports.
  explicit ProgressScope(std::function<void(double, const std::string&)> sink);
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;

  void Report(double fraction, const std::string& message) { sink_(fraction, message); }

 private:
  std::function<void(double, const std::string&)> sink_;
  ProgressScope* outer_;
};

namespace internal {
extern thread_local ProgressScope* current_progress_scope;
}  // namespace internal

// Whether anyone listens: lets a loop skip building its message.
inline bool ProgressWanted() { return internal::current_progress_scope != nullptr; }

inline void ReportProgress(double fraction, const std::string& message) {
  if (ProgressScope* s = internal::current_progress_scope) s->Report(fraction, message);
}

}  // namespace skeletonlab
