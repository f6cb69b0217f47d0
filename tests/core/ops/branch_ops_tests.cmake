# Tests of the branch-mode operations (SPEC 3.2), pose and transform-all, and of
# the algorithms they share (tests/core/algo); part of core_ops_tests.
list(APPEND SKELETONLAB_BRANCH_OPS_TESTS
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/polyline_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/catmull_rom_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/simplify_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/laplacian_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/spurious_test.cc
)
