# Node-mode operations (SPEC 3.1) and the rotation parameters they share with
# pose and transform-all.
list(APPEND SKELETONLAB_NODE_OPS_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/rotation.cc
)
