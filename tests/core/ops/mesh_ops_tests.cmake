# Tests of the operations with the document's mesh and check
# (docs/architecture.md, "Skeleton-wide" and "Check and extract"), on the exact
# analytic surfaces of testing/fake_surfaces.h; part of core_ops_tests.
list(APPEND SKELETONLAB_MESH_OPS_TESTS
  ${CMAKE_CURRENT_SOURCE_DIR}/fix_external_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/recenter_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/estimate_radii_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/align_to_mesh_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/check_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/ellipse_fit_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../algo/sqem_test.cc
)
