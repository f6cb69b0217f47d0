# doc_bench: one-node move, leaf removal and undo committed through the
# Document at 10 000 and 1 000 000 nodes, with the 1M / 10k ratios.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED CONFIG)
endif()
add_executable(doc_bench ${CMAKE_CURRENT_LIST_DIR}/doc_bench.cc)
target_link_libraries(doc_bench PRIVATE skeletonlab::core_doc benchmark::benchmark
                      skeletonlab_warnings)
# The real operations when the operations library has them, else equivalent
# EditBuilder edits (the benchmark says which).
if(TARGET skeletonlab_core_ops)
  get_target_property(_doc_bench_ops_sources skeletonlab_core_ops SOURCES)
  if(_doc_bench_ops_sources MATCHES "/move\\.cc" AND _doc_bench_ops_sources MATCHES "/remove_nodes\\.cc")
    target_link_libraries(doc_bench PRIVATE skeletonlab::core_ops)
    target_compile_definitions(doc_bench PRIVATE SKELETONLAB_BENCH_WITH_OPS=1)
  endif()
endif()
