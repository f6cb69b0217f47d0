# Operation tests, one binary; each group keeps its own list (see core/src/ops).
set(SKELETONLAB_NODE_OPS_TESTS)
set(SKELETONLAB_BRANCH_OPS_TESTS)
set(SKELETONLAB_MESH_OPS_TESTS)
include(${CMAKE_CURRENT_SOURCE_DIR}/node_ops_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/branch_ops_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_ops_tests.cmake OPTIONAL)
set(_ops_tests ${SKELETONLAB_NODE_OPS_TESTS} ${SKELETONLAB_BRANCH_OPS_TESTS}
    ${SKELETONLAB_MESH_OPS_TESTS})
if(_ops_tests AND TARGET skeletonlab_core_ops)
  skeletonlab_add_test(NAME core_ops_tests SOURCES ${_ops_tests} LIBS skeletonlab::core_ops)
  # The real skeletons of tests/data, once the readers exist (testing/real_skeletons.h).
  if(TARGET skeletonlab_testing_real)
    target_link_libraries(core_ops_tests PRIVATE skeletonlab_testing_real)
  endif()
endif()
