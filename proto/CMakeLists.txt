# The API: protobuf and gRPC code generated from proto/skeletonlab/v1/*.proto
# into one C++ library (skeletonlab_proto) and, for the Python client, into the
# build tree's python/skeletonlab/_proto package.

set(SKELETONLAB_PROTOS
  skeletonlab/v1/options.proto
  skeletonlab/v1/types.proto
  skeletonlab/v1/errors.proto
  skeletonlab/v1/operations.proto
  skeletonlab/v1/documents.proto
  skeletonlab/v1/editing.proto
  skeletonlab/v1/history.proto
  skeletonlab/v1/collaboration.proto
  skeletonlab/v1/meshes.proto
)
set(SKELETONLAB_PROTO_SOURCES ${SKELETONLAB_PROTOS} PARENT_SCOPE)

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${_gen})
set(_srcs)
set(_abs)
foreach(p ${SKELETONLAB_PROTOS})
  get_filename_component(dir ${p} DIRECTORY)
  get_filename_component(base ${p} NAME_WE)
  set(out ${_gen}/${dir}/${base})
  list(APPEND _srcs ${out}.pb.cc ${out}.grpc.pb.cc)
  list(APPEND _abs ${CMAKE_CURRENT_SOURCE_DIR}/${p})
  add_custom_command(
    OUTPUT ${out}.pb.cc ${out}.pb.h ${out}.grpc.pb.cc ${out}.grpc.pb.h
    COMMAND protobuf::protoc
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${_gen}
      --grpc_out=${_gen}
      --plugin=protoc-gen-grpc=${SKELETONLAB_GRPC_CPP_PLUGIN}
      ${CMAKE_CURRENT_SOURCE_DIR}/${p}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${p} ${SKELETONLAB_PROTOS}
    COMMENT "protoc ${p}"
    VERBATIM)
endforeach()

# The same files as one FileDescriptorSet with their comments, embedded in the
# library (and in the Python package) for the clients' help texts.
set(_desc ${_gen}/skeletonlab/v1/api.desc)
set(_desc_cc ${_gen}/skeletonlab/v1/api_descriptor_set.cc)
set(_desc_outs ${_desc_cc})
set(_desc_py_arg)
if(SKELETONLAB_BUILD_PYTHON)
  set(_desc_py ${CMAKE_BINARY_DIR}/python/skeletonlab/_proto/api_descriptor.py)
  list(APPEND _desc_outs ${_desc_py})
  set(_desc_py_arg -DPY=${_desc_py})
endif()
add_custom_command(
  OUTPUT ${_desc_outs}
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --include_source_info --include_imports
    --descriptor_set_out=${_desc}
    ${_abs}
  COMMAND ${CMAKE_COMMAND} -DDESC=${_desc} -DCXX=${_desc_cc} ${_desc_py_arg}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_descriptor.cmake
  DEPENDS ${_abs} ${CMAKE_CURRENT_SOURCE_DIR}/embed_descriptor.cmake
  COMMENT "protoc descriptor set (with comments)"
  VERBATIM)

add_library(skeletonlab_proto STATIC ${_srcs} ${_desc_cc} src/catalog.cc)
add_library(skeletonlab::proto ALIAS skeletonlab_proto)
target_include_directories(skeletonlab_proto SYSTEM PUBLIC ${_gen})
target_include_directories(skeletonlab_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skeletonlab_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# Python stubs: the private subpackage skeletonlab._proto.v1 of the Python
# client, generated into the build tree's python/ folder (client/python adds the
# hand-written modules beside it).
if(SKELETONLAB_BUILD_PYTHON)
  find_program(SKELETONLAB_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
  set(SKELETONLAB_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
  set(_stage ${CMAKE_CURRENT_BINARY_DIR}/python_stage)
  set(_py ${SKELETONLAB_PYTHON_DIR})
  set(_py_outs)
  set(_staged)
  foreach(p ${SKELETONLAB_PROTOS})
    get_filename_component(base ${p} NAME_WE)
    list(APPEND _staged ${_stage}/skeletonlab/_proto/v1/${base}.proto)
    list(APPEND _py_outs ${_py}/skeletonlab/_proto/v1/${base}_pb2.py
                         ${_py}/skeletonlab/_proto/v1/${base}_pb2_grpc.py)
  endforeach()
  add_custom_command(
    OUTPUT ${_py_outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_py}/skeletonlab/_proto/v1
    COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DSTAGE=${_stage}
            "-DPROTOS=${SKELETONLAB_PROTOS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_python.cmake
    COMMAND protobuf::protoc
      --proto_path=${_stage}
      --python_out=${_py}
      --grpc_python_out=${_py}
      --plugin=protoc-gen-grpc_python=${SKELETONLAB_GRPC_PYTHON_PLUGIN}
      ${_staged}
    COMMAND ${CMAKE_COMMAND} -E touch ${_py}/skeletonlab/_proto/__init__.py
            ${_py}/skeletonlab/_proto/v1/__init__.py
    DEPENDS ${_abs} ${CMAKE_CURRENT_SOURCE_DIR}/stage_python.cmake
    COMMENT "protoc (Python) skeletonlab._proto.v1"
    VERBATIM)
  add_custom_target(skeletonlab_python_stubs ALL DEPENDS ${_py_outs} ${_desc_py})
endif()
