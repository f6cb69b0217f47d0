# Node-mode operations (docs/architecture.md, "Node mode") and the rotation
# parameters they share with pose and transform-all.
list(APPEND SKELETONLAB_NODE_OPS_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/rotation.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/add_node.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/move.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/transform.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/set_radius.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/midpoint.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/slide.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/remove_nodes.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/copy.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/paste.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/merge.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/link.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/unlink.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/articulation.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/annotate.cc
)
