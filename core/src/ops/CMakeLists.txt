# Operations and the algorithms they share. Each group keeps its own source list
# so that groups can grow independently (groups: docs/architecture.md, "Operations"):
#   node_ops.cmake    SKELETONLAB_NODE_OPS_SOURCES    (node mode)
#   branch_ops.cmake  SKELETONLAB_BRANCH_OPS_SOURCES  (branch mode, pose, transform-all, algo/)
#   mesh_ops.cmake    SKELETONLAB_MESH_OPS_SOURCES    (the mesh operations and check, on SurfaceQuery)
set(SKELETONLAB_COMMON_OPS_SOURCES)
set(SKELETONLAB_NODE_OPS_SOURCES)
set(SKELETONLAB_BRANCH_OPS_SOURCES)
set(SKELETONLAB_MESH_OPS_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/common.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/node_ops.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/branch_ops.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_ops.cmake)
add_library(skeletonlab_core_ops STATIC
  ${SKELETONLAB_COMMON_OPS_SOURCES}
  ${SKELETONLAB_NODE_OPS_SOURCES}
  ${SKELETONLAB_BRANCH_OPS_SOURCES}
  ${SKELETONLAB_MESH_OPS_SOURCES})
add_library(skeletonlab::core_ops ALIAS skeletonlab_core_ops)
target_include_directories(skeletonlab_core_ops PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_ops PUBLIC skeletonlab_core_base
                      PRIVATE skeletonlab_warnings)
