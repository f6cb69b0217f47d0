# Documents: the skeleton with its revision, per-user undo history, selections,
# batches, and the per-user clipboard store (clipboard.h, header only).
add_library(skeletonlab_core_doc STATIC
  batch.cc
  document.cc
  history.cc
  selection.cc
)
add_library(skeletonlab::core_doc ALIAS skeletonlab_core_doc)
target_include_directories(skeletonlab_core_doc PRIVATE ${SKELETONLAB_CORE_SRC})
target_link_libraries(skeletonlab_core_doc PUBLIC skeletonlab_core_base PRIVATE skeletonlab_warnings)
