# The clients of skeletonlab-server: the C++ client library (cpp), the
# command-line client (cli), the Python package (python) and the Qt5 desktop
# editor (desktop). Each folder is added when present.
foreach(dir cpp cli python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(SKELETONLAB_BUILD_DESKTOP AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/desktop/CMakeLists.txt)
  add_subdirectory(desktop)
endif()
