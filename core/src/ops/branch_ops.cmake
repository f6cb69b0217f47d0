# Branch-mode operations (docs/architecture.md, "Branch mode"), pose and
# transform-all ("Skeleton-wide"), and the polyline algorithms they share (algo/).
list(APPEND SKELETONLAB_BRANCH_OPS_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/polyline.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/catmull_rom.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/simplify.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/laplacian.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/spurious.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/branch_util.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/prune.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/remove_branch.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/remove_spurious.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/resample.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/approximate.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/smooth.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/cleanup_clusters.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/pose.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/transform_all.cc
)
