# The conformance test: every operation of the descriptor reaches every
# client (server binding, CLI option table, Python method, desktop action),
# and every enum value has a name in each of them.
skeletonlab_add_test(NAME conformance_tests
  SOURCES conformance_test.cc
  LIBS skeletonlab_server_lib skeletonlab_cli_lib skeletonlab::desktop)
target_compile_definitions(conformance_tests PRIVATE
  SKELETONLAB_PYTHON_DIR="${SKELETONLAB_PYTHON_DIR}")
add_dependencies(conformance_tests skeletonlab_python)
