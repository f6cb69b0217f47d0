# Operations with the document's mesh (SPEC 3.3) and check (SPEC 3.4). They use
# the SurfaceQuery interface only, never CGAL; the fits they share live in algo/.
list(APPEND SKELETONLAB_MESH_OPS_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/ellipse_fit.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/sqem.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_geometry.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/fix_external.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/recenter.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/estimate_radii.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/align_to_mesh.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/check.cc
)
