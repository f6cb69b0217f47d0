skeletonlab_add_test(NAME core_base_tests
  SOURCES
    skeleton_test.cc
    topology_test.cc
    validate_test.cc
    ../edit/edit_test.cc
    ../edit/connectivity_test.cc
    ../edit/edit_builder_test.cc
    ../text/utf8_test.cc
  LIBS skeletonlab::core_base)
