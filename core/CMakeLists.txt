# The skeleton library. Layered static libraries, one per area, so that each
# area links only what it needs; skeletonlab::core is all of them.
#
#   base (status, text, graph, edit) <- io (skeleton formats)
#   base <- mesh (triangle meshes, mesh files)
#   base <- ops (operations, algo/; mesh operations use only the SurfaceQuery interface)
#   mesh <- cgal (the only code that includes CGAL: SurfaceQuery on an AABB tree, extraction)
#   base <- doc (document, per-user history, selection, clipboard)

set(SKELETONLAB_CORE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(SKELETONLAB_CORE_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_library(skeletonlab_core_base STATIC
  src/status.cc
  src/text/utf8.cc
  src/interrupt.cc
  src/progress.cc
  src/graph/annotations.cc
  src/graph/skeleton.cc
  src/graph/topology.cc
  src/graph/validate.cc
  src/edit/edit.cc
  src/edit/connectivity.cc
  src/edit/edit_builder.cc
  src/edit/diff.cc
)
add_library(skeletonlab::core_base ALIAS skeletonlab_core_base)
target_include_directories(skeletonlab_core_base
  PUBLIC ${SKELETONLAB_CORE_INCLUDE}
  PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_base PUBLIC Eigen3::Eigen PRIVATE skeletonlab_warnings)

foreach(area io mesh ops cgal doc)
  add_subdirectory(src/${area})
endforeach()

add_library(skeletonlab_core INTERFACE)
add_library(skeletonlab::core ALIAS skeletonlab_core)
target_link_libraries(skeletonlab_core INTERFACE skeletonlab_core_base)
foreach(area io mesh ops cgal doc)
  target_link_libraries(skeletonlab_core INTERFACE skeletonlab_core_${area})
endforeach()
