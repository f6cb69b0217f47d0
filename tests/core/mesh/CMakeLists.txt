skeletonlab_add_test(NAME core_mesh_tests
  SOURCES
    mesh_io_test.cc
    triangle_mesh_test.cc
  LIBS skeletonlab::core_mesh)
