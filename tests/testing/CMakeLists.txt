# Test helpers shared by every test binary: EXPECT_OK, ApplyValidateUndo and the
# catalogue of hand-made test skeletons.
add_library(skeletonlab_testing STATIC
  test_skeletons.cc
  test_util.cc
)
target_include_directories(skeletonlab_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(skeletonlab_testing PUBLIC
  SKELETONLAB_TEST_DATA_DIR="${SKELETONLAB_TEST_DATA_DIR}")
target_link_libraries(skeletonlab_testing PUBLIC skeletonlab::core_base GTest::gtest)
