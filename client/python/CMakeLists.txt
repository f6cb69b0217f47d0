# The Python package skeletonlab: the hand-written modules are copied next to
# the generated stubs (the private subpackage skeletonlab._proto) in the build
# tree's python/ folder, so PYTHONPATH=BUILD/python works without installing;
# `cmake --install BUILD --component python` installs the package into
# /usr/bin/python3's site-packages. The package also installs on its own
# (pyproject.toml, setup.py: `pip install client/python`); both builds make
# the stubs with the same script, generate_proto.py.
if(NOT SKELETONLAB_BUILD_PYTHON)
  return()
endif()

# The stubs: skeletonlab/_proto/v1/*_pb2.py and *_pb2_grpc.py, and
# skeletonlab/_proto/api_descriptor.py (the descriptor set with the .proto
# comments that skeletonlab.catalog reads).
find_program(SKELETONLAB_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
# The distribution's interpreter (the one that has python3-grpcio), else any:
# the generator needs the standard library only.
find_program(SKELETONLAB_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SKELETONLAB_PYTHON3)
  set(_generator_python ${SKELETONLAB_PYTHON3})
else()
  find_package(Python3 3.7 REQUIRED COMPONENTS Interpreter)
  set(_generator_python ${Python3_EXECUTABLE})
endif()
set(SKELETONLAB_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
set(_proto_out ${SKELETONLAB_PYTHON_DIR}/skeletonlab/_proto)
set(_proto_py ${_proto_out}/__init__.py ${_proto_out}/v1/__init__.py
              ${_proto_out}/api_descriptor.py)
set(_proto_deps)
foreach(p ${SKELETONLAB_PROTO_SOURCES})
  get_filename_component(base ${p} NAME_WE)
  list(APPEND _proto_py ${_proto_out}/v1/${base}_pb2.py ${_proto_out}/v1/${base}_pb2_grpc.py)
  list(APPEND _proto_deps ${PROJECT_SOURCE_DIR}/proto/${p})
endforeach()
add_custom_command(
  OUTPUT ${_proto_py}
  COMMAND ${_generator_python} ${CMAKE_CURRENT_SOURCE_DIR}/generate_proto.py
    --proto-dir ${PROJECT_SOURCE_DIR}/proto
    --out ${_proto_out}
    --protoc $<TARGET_FILE:protobuf::protoc>
    --grpc-python-plugin ${SKELETONLAB_GRPC_PYTHON_PLUGIN}
  DEPENDS ${_proto_deps} ${CMAKE_CURRENT_SOURCE_DIR}/generate_proto.py
  COMMENT "protoc (Python) skeletonlab._proto"
  VERBATIM)
add_custom_target(skeletonlab_python_stubs ALL DEPENDS ${_proto_py})

set(SKELETONLAB_PYTHON_MODULES
  skeletonlab/__init__.py
  skeletonlab/catalog.py
  skeletonlab/client.py
  skeletonlab/document.py
  skeletonlab/errors.py
  skeletonlab/model.py
  skeletonlab/operations.py
  skeletonlab/replica.py
)

set(_copied)
foreach(m ${SKELETONLAB_PYTHON_MODULES})
  set(out ${SKELETONLAB_PYTHON_DIR}/${m})
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${m} ${out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}
    COMMENT "python ${m}"
    VERBATIM)
  list(APPEND _copied ${out})
endforeach()
add_custom_target(skeletonlab_python ALL DEPENDS ${_copied})
add_dependencies(skeletonlab_python skeletonlab_python_stubs)

# Where `cmake --install` puts the package: the first site-packages directory
# of the distribution's interpreter.
if(SKELETONLAB_PYTHON3 AND NOT SKELETONLAB_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${SKELETONLAB_PYTHON3} -c "import site; print(site.getsitepackages()[0])"
    OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _site_rc)
  if(_site_rc EQUAL 0 AND _site)
    set(SKELETONLAB_PYTHON_INSTALL_DIR ${_site} CACHE PATH
        "Where the skeletonlab Python package is installed")
  endif()
endif()
# The whole package folder of the build tree: the modules above, the stubs
# (_proto/v1/*_pb2*.py) and _proto/api_descriptor.py, the descriptor set with
# the .proto comments that skeletonlab.catalog reads (all of them *.py).
if(SKELETONLAB_PYTHON_INSTALL_DIR)
  install(DIRECTORY ${SKELETONLAB_PYTHON_DIR}/skeletonlab
          DESTINATION ${SKELETONLAB_PYTHON_INSTALL_DIR}
          COMPONENT python
          FILES_MATCHING PATTERN "*.py"
          PATTERN "__pycache__" EXCLUDE)
else()
  message(STATUS "skeletonlab Python package: no /usr/bin/python3, not installable")
endif()
