# skeletonlab-bench: the load driver against a real server process.
set(_bench_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${_bench_gen})
add_custom_command(
  OUTPUT ${_bench_gen}/echo.pb.cc ${_bench_gen}/echo.pb.h ${_bench_gen}/echo.grpc.pb.cc
         ${_bench_gen}/echo.grpc.pb.h
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --proto_path=${PROJECT_SOURCE_DIR}/proto
    --cpp_out=${_bench_gen} --grpc_out=${_bench_gen}
    --plugin=protoc-gen-grpc=${SKELETONLAB_GRPC_CPP_PLUGIN}
    ${CMAKE_CURRENT_SOURCE_DIR}/echo.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/echo.proto
  COMMENT "protoc echo.proto"
  VERBATIM)
add_executable(skeletonlab-bench load_driver.cc ${_bench_gen}/echo.pb.cc
               ${_bench_gen}/echo.grpc.pb.cc)
target_include_directories(skeletonlab-bench PRIVATE ${_bench_gen})
target_link_libraries(skeletonlab-bench PRIVATE skeletonlab::proto gRPC::grpc++
                      skeletonlab_free_port skeletonlab_warnings)
target_compile_definitions(skeletonlab-bench PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>")
add_dependencies(skeletonlab-bench skeletonlab-server)
# skeletonlab-isolation-bench: latency while a long operation runs, and memory.
add_executable(skeletonlab-isolation-bench isolation_bench.cc)
target_link_libraries(skeletonlab-isolation-bench PRIVATE skeletonlab::proto gRPC::grpc++
                      skeletonlab_free_port skeletonlab_warnings)
target_compile_definitions(skeletonlab-isolation-bench PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>")
add_dependencies(skeletonlab-isolation-bench skeletonlab-server)
