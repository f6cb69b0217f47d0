# mesh_bench: the index build and the mesh operations (fix-external,
# estimate-radii, each recenter method, check) on 1 000 nodes over a
# 100 000-face mesh, and extraction of the real test meshes.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED CONFIG)
endif()
add_executable(mesh_bench ${CMAKE_CURRENT_LIST_DIR}/mesh_bench.cc)
target_compile_definitions(mesh_bench PRIVATE
  SKELETONLAB_TEST_MESH_DIR="${SKELETONLAB_TEST_DATA_DIR}/meshes")
target_link_libraries(mesh_bench PRIVATE skeletonlab::core_cgal skeletonlab::core_ops
                      benchmark::benchmark skeletonlab_warnings)
