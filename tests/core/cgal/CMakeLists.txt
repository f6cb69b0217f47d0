# CGAL-backed code on real and generated meshes: the surface index, extraction,
# and the mesh operations end to end on a real index.
skeletonlab_add_test(NAME core_cgal_tests
  SOURCES
    surface_query_test.cc
    extract_test.cc
    mesh_ops_test.cc
  LIBS skeletonlab::core_cgal skeletonlab::core_ops skeletonlab_testing_real)
