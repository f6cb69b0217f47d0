# The only code that includes CGAL: the SurfaceQuery on an AABB tree and the
# mean-curvature-flow extraction. CGAL headers cost about 40 s per translation
# unit, so they stay in these two files and out of every header.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.0 REQUIRED)
include(CGAL_Eigen3_support)

add_library(skeletonlab_core_cgal STATIC
  surface_index.cc
  extract.cc
)
add_library(skeletonlab::core_cgal ALIAS skeletonlab_core_cgal)
target_include_directories(skeletonlab_core_cgal PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_cgal
  PUBLIC skeletonlab_core_mesh
  PRIVATE CGAL::CGAL CGAL::Eigen3_support skeletonlab_warnings)
