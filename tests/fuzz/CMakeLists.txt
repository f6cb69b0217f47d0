# libFuzzer targets for every file reader (reader_fuzzer.cc, one binary per
# reader), run for a bounded time by the test suite and for longer by
# scripts/fuzz.
#
# libFuzzer needs the code under test compiled with Clang's coverage and
# sanitizer instrumentation, so the fuzzers live in their own build tree
# configured with -DSKELETONLAB_FUZZ=ON and clang++ (see the top-level
# CMakeLists.txt): in that tree this file builds them (target
# skeletonlab_fuzzers); in an ordinary tree it drives that build as an external
# project in BUILD/fuzz and registers one CTest test per reader
# (fuzz.<reader>, SKELETONLAB_FUZZ_SECONDS each, default 20).

set(SKELETONLAB_FUZZ_READERS
  skel cg cgr cskel polylines swc obj json skeleton_auto
  mesh_off mesh_obj mesh_ply mesh_stl mesh_auto)

if(SKELETONLAB_FUZZ)
  add_custom_target(skeletonlab_fuzzers)
  set(_index 0)
  foreach(reader ${SKELETONLAB_FUZZ_READERS})
    add_executable(fuzz_${reader} reader_fuzzer.cc)
    target_compile_definitions(fuzz_${reader} PRIVATE SKELETONLAB_FUZZ_READER=${_index})
    target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${reader} PRIVATE skeletonlab::core_io skeletonlab::core_mesh
                          skeletonlab_warnings)
    add_dependencies(skeletonlab_fuzzers fuzz_${reader})
    math(EXPR _index "${_index} + 1")
  endforeach()
  return()
endif()

option(SKELETONLAB_BUILD_FUZZERS
  "Build the fuzz targets with clang++ in BUILD/fuzz and run them in the tests" ON)
if(NOT SKELETONLAB_BUILD_FUZZERS)
  return()
endif()
find_program(SKELETONLAB_CLANGXX NAMES clang++ clang++-14)
if(NOT SKELETONLAB_CLANGXX)
  message(STATUS "tests/fuzz: no clang++ (Debian: clang); the fuzz targets are not built")
  return()
endif()
execute_process(COMMAND ${SKELETONLAB_CLANGXX} -print-file-name=libclang_rt.fuzzer-x86_64.a
                OUTPUT_VARIABLE _fuzzer_lib OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT EXISTS "${_fuzzer_lib}")
  message(STATUS "tests/fuzz: clang++ has no libFuzzer (Debian: libclang-rt-14-dev); "
                 "the fuzz targets are not built")
  return()
endif()

include(ExternalProject)
set(SKELETONLAB_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
set(_launcher)
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
ExternalProject_Add(skeletonlab_fuzz_build
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${SKELETONLAB_FUZZ_DIR}
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${SKELETONLAB_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
             -DSKELETONLAB_FUZZ=ON ${_launcher}
  BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR> --target skeletonlab_fuzzers
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON)

set(SKELETONLAB_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in the test suite")
foreach(reader ${SKELETONLAB_FUZZ_READERS})
  add_test(NAME fuzz.${reader}
    COMMAND ${CMAKE_COMMAND}
      -DFUZZER=${SKELETONLAB_FUZZ_DIR}/tests/fuzz/fuzz_${reader}
      -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/seeds/${reader}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${reader}
      -DSECONDS=${SKELETONLAB_FUZZ_SECONDS}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz.${reader} PROPERTIES TIMEOUT 600 LABELS fuzz)
endforeach()
