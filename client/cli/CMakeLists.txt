# skeletonlab: the command-line client (on skeletonlab::client). Everything
# but main() is a library, so that the conformance test can read the
# operation table the program uses.
find_package(nlohmann_json 3 REQUIRED)

add_library(skeletonlab_cli_lib STATIC
  args.cc
  commands.cc
  commands/collaboration.cc
  commands/common.cc
  commands/documents.cc
  commands/editing.cc
  commands/history.cc
  commands/meshes.cc
  commands/review.cc
  operations.cc
  output.cc
)
target_include_directories(skeletonlab_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skeletonlab_cli_lib PUBLIC skeletonlab::client nlohmann_json::nlohmann_json
                      PRIVATE skeletonlab_warnings)

add_executable(skeletonlab main.cc)
target_compile_definitions(skeletonlab PRIVATE SKELETONLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(skeletonlab PRIVATE skeletonlab_cli_lib skeletonlab_warnings)
install(TARGETS skeletonlab RUNTIME DESTINATION bin)
