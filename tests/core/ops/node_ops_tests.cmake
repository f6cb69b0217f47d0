# Tests of the node-mode operations (docs/architecture.md, "Node mode"), part of
# core_ops_tests.
list(APPEND SKELETONLAB_NODE_OPS_TESTS
  ${CMAKE_CURRENT_SOURCE_DIR}/add_node_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/move_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/transform_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/set_radius_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/midpoint_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/slide_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/remove_nodes_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/copy_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/paste_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/merge_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/link_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/unlink_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/articulation_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/annotations_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/node_ops_batch_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/rotation_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/fake_surfaces_test.cc
)
