# Operations with the document's mesh and check (docs/architecture.md,
# "Skeleton-wide" and "Check and extract"). They use the SurfaceQuery interface
# only, never CGAL; the fits they share live in algo/.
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
