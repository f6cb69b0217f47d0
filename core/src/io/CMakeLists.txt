# Skeleton file formats (SPEC section 5): one reader/writer pair per format, the
# dispatcher with format detection, and the shared import machinery.
add_library(skeletonlab_core_io STATIC
  assembler.cc
  export_util.cc
  file.cc
  format.cc
  report.cc
  skel_format.cc
  swc_format.cc
  text_scan.cc
)
add_library(skeletonlab::core_io ALIAS skeletonlab_core_io)
target_include_directories(skeletonlab_core_io PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_io PUBLIC skeletonlab_core_base PRIVATE skeletonlab_warnings)
