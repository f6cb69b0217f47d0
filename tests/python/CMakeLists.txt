# Tests of the Python package (client/python) against a real skeletonlab-server
# process: each module starts its own server on a free port with a temporary
# data directory. Run with the distribution's interpreter, which has
# python3-grpcio, python3-protobuf and python3-pytest.
if(NOT SKELETONLAB_BUILD_PYTHON)
  return()
endif()

set(SKELETONLAB_PYTHON_TESTS
  test_annotations
  test_api
  test_arrays
  test_check_report
  test_collaboration
  test_connection
  test_examples
  test_mesh
  test_operations
  test_package
  test_replica
  test_review
  test_swc
  test_instances
)

foreach(t ${SKELETONLAB_PYTHON_TESTS})
  add_test(NAME python.${t}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${t} PROPERTIES
    TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${SKELETONLAB_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;SKELETONLAB_SERVER_BIN=$<TARGET_FILE:skeletonlab-server>;SKELETONLAB_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;SKELETONLAB_EXAMPLES=${PROJECT_SOURCE_DIR}/client/python/examples;SKELETONLAB_PYTHON_DIR=${SKELETONLAB_PYTHON_DIR}")
endforeach()
