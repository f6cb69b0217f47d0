# The clients of skeletonlab-server: the C++ client library (cpp), the
# command-line client (cli), the Python package (python) and the Qt5 desktop
# editor (desktop).
add_subdirectory(cpp)
add_subdirectory(cli)
add_subdirectory(python)
if(SKELETONLAB_BUILD_DESKTOP)
  add_subdirectory(desktop)
endif()
