# skeletonlab-desktop: the Qt5 editor. A library (model/ without widgets,
# view/, tools/) that the tests drive, and the executable. Uses the client
# library only (never core).
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Gui Widgets)

add_library(skeletonlab_desktop_lib STATIC
  model/document_mirror.cc
  model/document_model.cc
  model/error_text.cc
  model/session.cc
  tools/commander.cc
  tools/drag_stream.cc
  tools/interaction.cc
  tools/operations.cc
  tools/picking.cc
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
# Headers are included as "client/desktop/<area>/<name>.h".
target_include_directories(skeletonlab_desktop_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skeletonlab_desktop_lib
  PUBLIC skeletonlab::client Qt5::Widgets Qt5::Gui Qt5::Core
  PRIVATE skeletonlab_warnings)

add_executable(skeletonlab-desktop main.cc)
target_link_libraries(skeletonlab-desktop PRIVATE skeletonlab_desktop_lib skeletonlab_warnings)
install(TARGETS skeletonlab-desktop RUNTIME DESTINATION bin)
