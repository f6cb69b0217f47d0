# Tests of the node-mode operations (SPEC 3.1), part of core_ops_tests.
list(APPEND SKELETONLAB_NODE_OPS_TESTS
  ${CMAKE_CURRENT_SOURCE_DIR}/rotation_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/fake_surfaces_test.cc
)
