find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

set(SKELETONLAB_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_subdirectory(testing)

# skeletonlab_add_test(NAME name SOURCES ... LIBS ...): one GoogleTest binary,
# each of its tests registered with CTest.
function(skeletonlab_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} skeletonlab_testing GTest::gmock GTest::gtest_main
                        skeletonlab_warnings)
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(core)
if(SKELETONLAB_BUILD_SERVER)
  add_subdirectory(server)
  add_subdirectory(client)
  add_subdirectory(cli)
  if(SKELETONLAB_BUILD_DESKTOP)
    add_subdirectory(desktop)
  endif()
  add_subdirectory(python)
  if(SKELETONLAB_BUILD_DESKTOP AND SKELETONLAB_BUILD_PYTHON)
    add_subdirectory(conformance)
  endif()
  # The Docker image's runtime stage installs the packages this script finds
  # for the two programs: it must find one for every library they load.
  add_test(NAME docker.runtime_packages
    COMMAND ${PROJECT_SOURCE_DIR}/docker/runtime-packages.sh
            $<TARGET_FILE:skeletonlab-server> $<TARGET_FILE:skeletonlab>)
  set_tests_properties(docker.runtime_packages PROPERTIES
    PASS_REGULAR_EXPRESSION "libgrpc" FAIL_REGULAR_EXPRESSION "no package holds")
  # The README's first command, end to end without a display.
  add_test(NAME main_job.scripts_run
    COMMAND ${PROJECT_SOURCE_DIR}/tests/scripts/run_test.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_BINARY_DIR})
  set_tests_properties(main_job.scripts_run PROPERTIES TIMEOUT 300)
endif()

if(SKELETONLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
