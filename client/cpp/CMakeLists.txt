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

# DocumentService.ShareDocument arrives with access control: the client offers
# it when the API has it (checked again whenever documents.proto changes).
set(_documents_proto ${PROJECT_SOURCE_DIR}/proto/skeletonlab/v1/documents.proto)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_documents_proto})
file(READ ${_documents_proto} _documents_text)
string(FIND "${_documents_text}" "rpc ShareDocument(" _share_at)
if(NOT _share_at EQUAL -1)
  target_compile_definitions(skeletonlab_client PUBLIC SKELETONLAB_API_HAS_SHARE=1)
endif()
