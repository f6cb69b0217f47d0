# Test helpers shared by every test binary: EXPECT_OK, ApplyValidateUndo and the
# catalogue of hand-made test skeletons.
add_library(skeletonlab_testing STATIC
  test_skeletons.cc
  test_util.cc
  fake_surfaces.cc
)
target_include_directories(skeletonlab_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(skeletonlab_testing PUBLIC
  SKELETONLAB_TEST_DATA_DIR="${SKELETONLAB_TEST_DATA_DIR}")
target_link_libraries(skeletonlab_testing PUBLIC skeletonlab::core_base GTest::gtest
                      skeletonlab_free_port)

# The real skeletons of tests/data loaded through the readers: for tests that run
# an operation over every test skeleton. Needs the io library.
add_library(skeletonlab_testing_real STATIC real_skeletons.cc)
target_link_libraries(skeletonlab_testing_real PUBLIC skeletonlab_testing skeletonlab::core_io)

# A free TCP port for test servers; no dependencies (the client tests and the
# load driver link it without the core).
add_library(skeletonlab_free_port STATIC free_port.cc)
target_include_directories(skeletonlab_free_port PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# API skeletons (ChainProto) for the server and client tests; needs the
# generated API only (the client tests link no core).
if(SKELETONLAB_BUILD_SERVER)
  add_library(skeletonlab_testing_proto STATIC chain_proto.cc)
  target_include_directories(skeletonlab_testing_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(skeletonlab_testing_proto PUBLIC skeletonlab::proto
                        PRIVATE skeletonlab_warnings)

  # A real PostgreSQL server in a temporary directory (postgres_server.h), for
  # the store tests; needs PostgreSQL 15 (postgresql-15) at run time.
  add_library(skeletonlab_testing_postgres STATIC postgres_server.cc)
  target_include_directories(skeletonlab_testing_postgres PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(skeletonlab_testing_postgres PUBLIC PkgConfig::LIBPQ
                        PRIVATE skeletonlab_warnings)
endif()
