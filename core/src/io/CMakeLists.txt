# Skeleton file formats (docs/architecture.md, "Formats"): one reader/writer
# pair per format, the dispatcher with format detection, and the shared import
# machinery.
add_library(skeletonlab_core_io STATIC
  assembler.cc
  cg_format.cc
  cskel_format.cc
  export_util.cc
  file.cc
  format.cc
  header_text.cc
  json.cc
  native_json_format.cc
  obj_format.cc
  polylines_format.cc
  report.cc
  skel_format.cc
  skeleton_io.cc
  swc_format.cc
  text_scan.cc
  weld.cc
)
add_library(skeletonlab::core_io ALIAS skeletonlab_core_io)
target_include_directories(skeletonlab_core_io PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_io PUBLIC skeletonlab_core_base PRIVATE skeletonlab_warnings)
