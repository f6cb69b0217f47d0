# skeletonlab-desktop: the Qt5 editor. Three parts that the tests drive, and
# the executable. Uses the client library only (never core).
#
#   skeletonlab::desktop_model  model/: the document, its mirror, the session,
#                               the review marks.
#                               Qt5::Core and Qt5::Gui only: the build refuses
#                               a widget there.
#   skeletonlab::desktop        tools/ (gestures, the action catalogue, one
#                               file per action in tools/actions/) and view/.
#
# The actions register themselves when their object files are loaded, so
# skeletonlab::desktop is an OBJECT library: every program that links it
# directly gets every action (a static archive would drop the files nothing
# refers to). Every action file is listed: a deleted one breaks the build. An
# operation without a file of its own gets the generic action (a form built
# from its message's fields, tools/actions/generic.cc).
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Gui Widgets)

add_library(skeletonlab_desktop_model STATIC
  model/document_mirror.cc
  model/document_model.cc
  model/error_text.cc
  model/review_marks.cc
  model/session.cc
)
add_library(skeletonlab::desktop_model ALIAS skeletonlab_desktop_model)
set_target_properties(skeletonlab_desktop_model PROPERTIES AUTOMOC ON)
# Headers are included as "client/desktop/<area>/<name>.h".
target_include_directories(skeletonlab_desktop_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skeletonlab_desktop_model
  PUBLIC skeletonlab::client Qt5::Gui Qt5::Core
  PRIVATE skeletonlab_warnings)

add_library(skeletonlab_desktop_lib OBJECT
  tools/action_context.cc
  tools/command_parts.cc
  tools/commander.cc
  tools/drag_stream.cc
  tools/interaction.cc
  tools/node_list.cc
  tools/operations.cc
  tools/picking.cc
  tools/actions/add_node.cc
  tools/actions/align_to_mesh.cc
  tools/actions/approximate.cc
  tools/actions/articulation.cc
  tools/actions/check.cc
  tools/actions/cleanup_clusters.cc
  tools/actions/clipboard.cc
  tools/actions/edit.cc
  tools/actions/estimate_radii.cc
  tools/actions/file.cc
  tools/actions/fix_external.cc
  tools/actions/generic.cc
  tools/actions/help.cc
  tools/actions/link.cc
  tools/actions/lock.cc
  tools/actions/members.cc
  tools/actions/merge.cc
  tools/actions/midpoint.cc
  tools/actions/move.cc
  tools/actions/pose.cc
  tools/actions/prune.cc
  tools/actions/recenter.cc
  tools/actions/remove.cc
  tools/actions/remove_branch.cc
  tools/actions/remove_spurious.cc
  tools/actions/resample.cc
  tools/actions/review.cc
  tools/actions/select.cc
  tools/actions/set_radius.cc
  tools/actions/set_type.cc
  tools/actions/slide.cc
  tools/actions/smooth.cc
  tools/actions/tag.cc
  tools/actions/transform.cc
  tools/actions/transform_all.cc
  tools/actions/view.cc
  view/camera.cc
  view/dialogs.cc
  view/icons.cc
  view/main_window.cc
  view/panels.cc
  view/renderer.cc
  view/viewport.cc
)
add_library(skeletonlab::desktop ALIAS skeletonlab_desktop_lib)
set_target_properties(skeletonlab_desktop_lib PROPERTIES AUTOMOC ON)
target_link_libraries(skeletonlab_desktop_lib
  PUBLIC skeletonlab_desktop_model Qt5::Widgets Qt5::Gui Qt5::Core
  PRIVATE skeletonlab_warnings)

add_executable(skeletonlab-desktop main.cc)
target_link_libraries(skeletonlab-desktop PRIVATE skeletonlab_desktop_lib skeletonlab_warnings)
install(TARGETS skeletonlab-desktop RUNTIME DESTINATION bin)
