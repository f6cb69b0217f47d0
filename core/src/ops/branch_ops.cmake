# Branch-mode operations (SPEC 3.2), pose and transform-all (SPEC 3.3), and the
# polyline algorithms they share (algo/).
list(APPEND SKELETONLAB_BRANCH_OPS_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/polyline.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/catmull_rom.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/simplify.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/laplacian.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/spurious.cc
)
