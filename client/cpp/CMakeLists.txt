# skeletonlab::client: connection, typed calls and the document replica, on the
# generated stubs only (no core).
find_package(gRPC CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_library(skeletonlab_client STATIC
  client.cc
  connection.cc
  error.cc
  replica.cc
  replica_state.cc
)
add_library(skeletonlab::client ALIAS skeletonlab_client)
# Headers are included as "client/cpp/<name>.h".
target_include_directories(skeletonlab_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skeletonlab_client
  PUBLIC skeletonlab::proto gRPC::grpc++ Threads::Threads
  PRIVATE skeletonlab_warnings)
