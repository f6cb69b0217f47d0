#include "skeletonlab/interrupt.h"

#include <utility>

namespace skeletonlab {

namespace internal {
thread_local InterruptScope* current_interrupt_scope = nullptr;
}  // namespace internal

InterruptScope::InterruptScope(std::function<Status()> check)
    : check_(std::move(check)), outer_(internal::current_interrupt_scope) {
  internal::current_interrupt_scope = this;
}

InterruptScope::~InterruptScope() { internal::current_interrupt_scope = outer_; }

void InterruptScope::Check() {
  if (!check_) return;
  Status st = check_();
  if (!st.ok()) throw Interrupted{std::move(st)};
}

}  // namespace skeletonlab
