# End-to-end tests of the command-line client: pytest drives the real
# `skeletonlab` binary against a real `skeletonlab-server` process on a free
# port with a temporary data directory. Needs the distribution's python3 with
# pytest (python3-pytest).
find_program(SKELETONLAB_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SKELETONLAB_SYSTEM_PYTHON)
  message(STATUS "tests/cli: no /usr/bin/python3; the CLI tests are not registered")
  return()
endif()

set(_cli_tests
  test_cli_documents.py
  test_cli_editing.py
  test_cli_mesh.py
  test_cli_access.py
  test_cli_annotations.py
  test_cli_review.py
  test_cli_postgres.py
)
foreach(t ${_cli_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli.${name}
    COMMAND ${SKELETONLAB_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/${t}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES
    TIMEOUT 900
    ENVIRONMENT "SKELETONLAB_CLI=$<TARGET_FILE:skeletonlab>;SKELETONLAB_SERVER_BIN=$<TARGET_FILE:skeletonlab-server>;SKELETONLAB_TEST_DATA=${SKELETONLAB_TEST_DATA_DIR}")
endforeach()
