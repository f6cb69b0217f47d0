skeletonlab_add_test(NAME core_io_tests
  SOURCES
    cg_format_test.cc
    cskel_format_test.cc
    native_json_format_test.cc
    obj_format_test.cc
    polylines_format_test.cc
    real_skeletons_test.cc
    skel_format_test.cc
    skeleton_io_test.cc
    swc_format_test.cc
  LIBS skeletonlab::core_io skeletonlab_testing_real)
