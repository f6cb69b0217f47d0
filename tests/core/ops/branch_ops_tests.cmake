# Tests of the branch-mode operations (docs/architecture.md, "Branch mode"), pose
# and transform-all, and of the algorithms they share (tests/core/algo); part of
# core_ops_tests.
list(APPEND SKELETONLAB_BRANCH_OPS_TESTS
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/polyline_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/catmull_rom_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/simplify_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/laplacian_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/spurious_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/prune_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/remove_branch_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/remove_spurious_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/resample_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/approximate_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/smooth_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/cleanup_clusters_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/pose_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/transform_all_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cc
)
