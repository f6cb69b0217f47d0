# io_bench: writes and reads a generated skeleton (1 000 000 nodes by default)
# in .skel and native JSON; prints times, sizes and memory per node.
add_executable(io_bench ${CMAKE_CURRENT_SOURCE_DIR}/io_bench.cc)
target_link_libraries(io_bench PRIVATE skeletonlab::core_io skeletonlab_warnings)
