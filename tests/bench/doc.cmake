# doc_bench: one-node move, leaf removal and undo committed through the
# Document at 10 000 and 1 000 000 nodes, with the 1M / 10k ratios.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED CONFIG)
endif()
add_executable(doc_bench ${CMAKE_CURRENT_LIST_DIR}/doc_bench.cc)
target_link_libraries(doc_bench PRIVATE skeletonlab::core_doc skeletonlab::core_ops
                      benchmark::benchmark skeletonlab_warnings)
