# Protocol tests through an in-process channel, and end-to-end tests of the
# real server process.
skeletonlab_add_test(NAME server_tests
  SOURCES
    server_test_util.cc
    protocol_test.cc
    store_test.cc
    e2e_test.cc
  LIBS skeletonlab::server)
target_compile_definitions(server_tests PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>")
add_dependencies(server_tests skeletonlab-server)
