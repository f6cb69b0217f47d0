// Shared test helpers: status matchers and the apply / validate / undo check
// that every operation's test runs.
#pragma once

#include <gtest/gtest.h>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab::testing {

inline const Status& ToStatus(const Status& s) { return s; }
template <typename T>
const Status& ToStatus(const StatusOr<T>& s) {
  return s.status();
}

// Applies `edit` to a copy of `original` and checks: Apply is OK, Validate is OK,
// the number of components did not grow, and applying Inverse(edit) restores
// `original` exactly (Validate OK again). The edited copy is stored in `after`
// when given.
::testing::AssertionResult ApplyValidateUndo(const Skeleton& original, const Edit& edit,
                                             Skeleton* after = nullptr);

// Applies and aborts the test on failure: for building test state.
Skeleton Applied(const Skeleton& s, const Edit& e);

}  // namespace skeletonlab::testing

#define EXPECT_OK(expr)                                                            \
  do {                                                                             \
    const ::skeletonlab::Status skl_s_ = ::skeletonlab::testing::ToStatus(expr);                   \
    EXPECT_TRUE(skl_s_.ok()) << #expr << " -> " << skl_s_.ToString();              \
  } while (false)
#define ASSERT_OK(expr)                                                            \
  do {                                                                             \
    const ::skeletonlab::Status skl_s_ = ::skeletonlab::testing::ToStatus(expr);                   \
    ASSERT_TRUE(skl_s_.ok()) << #expr << " -> " << skl_s_.ToString();              \
  } while (false)
// Expects a non-OK status with the given StatusCode (kFailedPrecondition, ...).
#define EXPECT_CODE(expr, code_name)                                               \
  do {                                                                             \
    const ::skeletonlab::Status skl_s_ = ::skeletonlab::testing::ToStatus(expr);                   \
    EXPECT_EQ(skl_s_.code(), ::skeletonlab::StatusCode::code_name)                 \
        << #expr << " -> " << skl_s_.ToString();                                   \
  } while (false)
