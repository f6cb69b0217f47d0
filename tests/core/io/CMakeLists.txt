skeletonlab_add_test(NAME core_io_tests
  SOURCES
    skel_format_test.cc
    swc_format_test.cc
    real_skeletons_test.cc
  LIBS skeletonlab::core_io skeletonlab_testing_real)
