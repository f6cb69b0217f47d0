# skeletonlab-server and its library (the tests link the library).

# Server-internal records (undo steps, selections, snapshots).
set(_rec_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${_rec_gen}/store)
add_custom_command(
  OUTPUT ${_rec_gen}/store/records.pb.cc ${_rec_gen}/store/records.pb.h
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --proto_path=${PROJECT_SOURCE_DIR}/proto
    --cpp_out=${_rec_gen}
    ${CMAKE_CURRENT_SOURCE_DIR}/store/records.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/store/records.proto
  COMMENT "protoc store/records.proto"
  VERBATIM)

# SHA-256, random bytes and constant-time compares for tokens and mesh ids.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

add_library(skeletonlab_server_lib STATIC
  ${_rec_gen}/store/records.pb.cc
  auth.cc
  call_context.cc
  commands.cc
  convert/convert.cc
  convert/formats.cc
  convert/text.cc
  document_annotations.cc
  document_comments.cc
  document_review.cc
  document_reviews.cc
  document_state.cc
  document_watch.cc
  log.cc
  mesh_commands.cc
  registry.cc
  forwarding.cc
  server.cc
  services/collaboration_service.cc
  services/common.cc
  services/document_service.cc
  services/edit_service.cc
  services/history_service.cc
  services/mesh_service.cc
  services/request_errors.cc
  store/commit_journal.cc
  store/group_commit.cc
  store/postgres_store.cc
  store/record_codec.cc
  store/sqlite_store.cc
  undo_stack_mirror.cc
  watch_hub.cc
  work_pool.cc
)
add_library(skeletonlab::server ALIAS skeletonlab_server_lib)
target_include_directories(skeletonlab_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${_rec_gen})
target_link_libraries(skeletonlab_server_lib
  PUBLIC skeletonlab::core skeletonlab::proto gRPC::grpc++ gRPC::grpc++_reflection
         SQLite::SQLite3 PkgConfig::LIBPQ  # libpq: found in the top-level CMakeLists.txt
  PRIVATE OpenSSL::Crypto skeletonlab_warnings)

add_executable(skeletonlab-server main.cc)
target_link_libraries(skeletonlab-server PRIVATE skeletonlab_server_lib skeletonlab_warnings)
install(TARGETS skeletonlab-server RUNTIME DESTINATION bin)
