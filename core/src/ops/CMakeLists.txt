# Operations and the algorithms they share. Each group keeps its own source list
# so that groups can grow independently:
#   node_ops.cmake    SKELETONLAB_NODE_OPS_SOURCES    (SPEC 3.1)
#   branch_ops.cmake  SKELETONLAB_BRANCH_OPS_SOURCES  (SPEC 3.2, pose, transform-all, algo/)
#   mesh_ops.cmake    SKELETONLAB_MESH_OPS_SOURCES    (SPEC 3.3 and check, on SurfaceQuery)
set(SKELETONLAB_COMMON_OPS_SOURCES)
set(SKELETONLAB_NODE_OPS_SOURCES)
set(SKELETONLAB_BRANCH_OPS_SOURCES)
set(SKELETONLAB_MESH_OPS_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/common.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/node_ops.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/branch_ops.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_ops.cmake OPTIONAL)
set(_ops_sources ${SKELETONLAB_COMMON_OPS_SOURCES} ${SKELETONLAB_NODE_OPS_SOURCES} ${SKELETONLAB_BRANCH_OPS_SOURCES}
    ${SKELETONLAB_MESH_OPS_SOURCES})
if(_ops_sources)
  add_library(skeletonlab_core_ops STATIC ${_ops_sources})
  add_library(skeletonlab::core_ops ALIAS skeletonlab_core_ops)
  target_include_directories(skeletonlab_core_ops PRIVATE ${SKELETONLAB_CORE_SRC})
  target_link_libraries(skeletonlab_core_ops PUBLIC skeletonlab_core_base
                        PRIVATE skeletonlab_warnings)
endif()
