#include "testing/test_util.h"

#include "skeletonlab/graph/topology.h"
#include "skeletonlab/graph/validate.h"

namespace skeletonlab::testing {

::testing::AssertionResult ApplyValidateUndo(const Skeleton& original, const Edit& edit,
                                             Skeleton* after) {
  Skeleton s = original;
  Status st = Apply(edit, &s);
  if (!st.ok()) return ::testing::AssertionFailure() << "Apply: " << st.ToString();
  st = Validate(s);
  if (!st.ok()) return ::testing::AssertionFailure() << "Validate after apply: " << st.ToString();
  std::size_t before_c = CountComponents(original), after_c = CountComponents(s);
  if (after_c > before_c)
    return ::testing::AssertionFailure()
           << "components grew from " << before_c << " to " << after_c;
  if (after != nullptr) *after = s;
  st = Apply(Inverse(edit), &s);
  if (!st.ok()) return ::testing::AssertionFailure() << "Apply(Inverse): " << st.ToString();
  st = Validate(s);
  if (!st.ok()) return ::testing::AssertionFailure() << "Validate after undo: " << st.ToString();
  if (!(s == original))
    return ::testing::AssertionFailure()
           << "undo did not restore the original:\n" << Skeleton::Describe(original, s);
  return ::testing::AssertionSuccess();
}

Skeleton Applied(const Skeleton& s, const Edit& e) {
  Skeleton out = s;
  Status st = Apply(e, &out);
  if (!st.ok()) {
    ADD_FAILURE() << "Apply: " << st.ToString();
  }
  return out;
}

}  // namespace skeletonlab::testing
