# skeletonlab: the command-line client (on skeletonlab::client).
find_package(nlohmann_json 3 REQUIRED)

add_executable(skeletonlab
  args.cc
  commands.cc
  main.cc
  operations.cc
  output.cc
)
target_compile_definitions(skeletonlab PRIVATE SKELETONLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(skeletonlab PRIVATE skeletonlab::client nlohmann_json::nlohmann_json
                      skeletonlab_warnings)
install(TARGETS skeletonlab RUNTIME DESTINATION bin)
