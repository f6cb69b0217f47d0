# Tests of the C++ client library (skeletonlab::client): ReplicaState on
# hand-made events, and the typed calls and the replica against a real
# skeletonlab-server process. Links the client library only (no core), like
# the clients themselves, so it does not use skeletonlab_add_test.
add_executable(client_tests
  client_test.cc
  replica_state_test.cc
  replica_test.cc
  server_process.cc
)
target_link_libraries(client_tests PRIVATE skeletonlab::client skeletonlab_free_port
                      skeletonlab_testing_proto GTest::gtest_main
                      skeletonlab_warnings)
target_compile_definitions(client_tests PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>")
add_dependencies(client_tests skeletonlab-server)
gtest_discover_tests(client_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
