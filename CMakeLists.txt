cmake_minimum_required(VERSION 3.22)
project(SkeletonLab VERSION 0.1.0 LANGUAGES CXX)

option(SKELETONLAB_BUILD_TESTS "Build the test suite" ON)
option(SKELETONLAB_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SKELETONLAB_BUILD_DESKTOP "Build the Qt5 desktop editor" ON)
option(SKELETONLAB_BUILD_PYTHON "Generate the Python client's stubs" ON)
option(SKELETONLAB_BUILD_SERVER "Build the gRPC server and the clients" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(SKELETONLAB_CCACHE ccache)
if(SKELETONLAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SKELETONLAB_CCACHE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Warnings for our own targets only.
add_library(skeletonlab_warnings INTERFACE)
target_compile_options(skeletonlab_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# A tree for the fuzz targets only (tests/fuzz): Clang, with the whole core
# instrumented for libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer.
# An ordinary tree builds one in BUILD/fuzz by itself; scripts/fuzz runs them.
option(SKELETONLAB_FUZZ "Build only the fuzz targets, instrumented (Clang)" OFF)
if(SKELETONLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SKELETONLAB_FUZZ needs Clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(core)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
if(SKELETONLAB_BUILD_SERVER)
  # Found here so that their imported targets are visible in every folder.
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  find_package(SQLite3 REQUIRED)
  # libpq, for the PostgreSQL store and its tests' server (Debian: libpq-dev).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
  find_program(SKELETONLAB_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
endif()

if(SKELETONLAB_BUILD_TESTS OR SKELETONLAB_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SKELETONLAB_BUILD_TESTS)
  # The fuzz targets' own instrumented tree, and a bounded run of each.
  add_subdirectory(tests/fuzz)
endif()
