#include "skeletonlab/progress.h"

#include <utility>

namespace skeletonlab {
namespace internal {
thread_local ProgressScope* current_progress_scope = nullptr;
}  // namespace internal

ProgressScope::ProgressScope(std::function<void(double, const std::string&)> sink)
    : sink_(std::move(sink)), outer_(internal::current_progress_scope) {
  internal::current_progress_scope = this;
}

ProgressScope::~ProgressScope() { internal::current_progress_scope = outer_; }

}  // namespace skeletonlab
