# Operation tests, one binary; each group keeps its own list (see core/src/ops).
set(SKELETONLAB_NODE_OPS_TESTS)
set(SKELETONLAB_BRANCH_OPS_TESTS)
set(SKELETONLAB_MESH_OPS_TESTS)
include(${CMAKE_CURRENT_SOURCE_DIR}/node_ops_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/branch_ops_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_ops_tests.cmake)
# With the real skeletons of tests/data (testing/real_skeletons.h).
skeletonlab_add_test(NAME core_ops_tests
  SOURCES ${SKELETONLAB_NODE_OPS_TESTS} ${SKELETONLAB_BRANCH_OPS_TESTS}
          ${SKELETONLAB_MESH_OPS_TESTS}
  LIBS skeletonlab::core_ops skeletonlab::core_doc skeletonlab_testing_real)
