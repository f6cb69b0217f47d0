# Protocol tests through an in-process channel, end-to-end tests of the real
# server process, and the stored undo stacks (undo_stack_mirror_test.cc).
skeletonlab_add_test(NAME server_tests
  SOURCES
    server_test_util.cc
    protocol_test.cc
    boundary_test.cc
    store_test.cc
    commit_journal_test.cc
    e2e_test.cc
    isolation_test.cc
    undo_stack_mirror_test.cc
  LIBS skeletonlab::server skeletonlab_testing_proto)
target_compile_definitions(server_tests PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>")
add_dependencies(server_tests skeletonlab-server)

# Access control, TLS, limits and hostile input, end to end through the real
# server process (tests/server/security_test_util.h); the auth file unit tests.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
skeletonlab_add_test(NAME security_tests
  SOURCES
    server_test_util.cc
    security_test_util.cc
    test_certs.cc
    auth_test.cc
    access_e2e_test.cc
    revocation_e2e_test.cc
    tls_e2e_test.cc
    limits_e2e_test.cc
    hostile_e2e_test.cc
  LIBS skeletonlab::server skeletonlab_testing_proto OpenSSL::Crypto)
target_compile_definitions(security_tests PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>"
  SKELETONLAB_TEST_DATA_DIR="${SKELETONLAB_TEST_DATA_DIR}")
add_dependencies(security_tests skeletonlab-server)

# The clients' token and TLS options (the CLI and the Python package) against
# the server with an auth file and mutual TLS; certificates from
# skeletonlab_test_certs.
add_executable(skeletonlab_test_certs make_test_certs.cc test_certs.cc)
target_link_libraries(skeletonlab_test_certs PRIVATE OpenSSL::Crypto skeletonlab_warnings)
if(SKELETONLAB_BUILD_PYTHON AND EXISTS /usr/bin/python3)
  add_test(NAME server.clients_access
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/clients_access_test.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(server.clients_access PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${SKELETONLAB_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;SKELETONLAB_SERVER_BIN=$<TARGET_FILE:skeletonlab-server>;SKELETONLAB_CLI=$<TARGET_FILE:skeletonlab>;SKELETONLAB_TEST_CERTS=$<TARGET_FILE:skeletonlab_test_certs>")
endif()

# The store's conformance suite: the same checks through the Store interface
# against SQLite and against a real PostgreSQL 15 started for the run
# (skeletonlab_testing_postgres; scripts/setup installs postgresql-15). The
# postgres tests fail, never skip, when PostgreSQL cannot start.
skeletonlab_add_test(NAME store_conformance_tests
  SOURCES store_conformance_test.cc
  LIBS skeletonlab::server skeletonlab_testing_postgres PkgConfig::LIBPQ)
