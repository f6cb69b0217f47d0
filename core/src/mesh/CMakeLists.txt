# Triangle meshes as plain arrays: mesh files (OFF, OBJ, PLY, STL), polygon
# triangulation, mesh facts (components, closed, manifold), simple shapes.
# No CGAL here: core/src/cgal builds its index from these arrays.
add_library(skeletonlab_core_mesh STATIC
  triangle_mesh.cc
  mesh_io.cc
  off_reader.cc
  obj_reader.cc
  ply_reader.cc
  stl_reader.cc
  shapes.cc
)
add_library(skeletonlab::core_mesh ALIAS skeletonlab_core_mesh)
target_include_directories(skeletonlab_core_mesh PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_mesh PUBLIC skeletonlab_core_base
                      PRIVATE skeletonlab_warnings)
