# ops_bench: resample, approximate and remove-spurious (and smooth,
# cleanup-clusters) over every branch of a generated 1 000 000-node skeleton,
# and the 1M / 10k ratio of a single-branch resample.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED CONFIG)
endif()
add_executable(ops_bench ${CMAKE_CURRENT_LIST_DIR}/ops_bench.cc)
target_link_libraries(ops_bench PRIVATE skeletonlab::core_ops benchmark::benchmark
                      skeletonlab_warnings)
