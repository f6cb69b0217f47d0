# Benchmarks print figures; they are not tests.
foreach(area io mesh ops doc)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
endforeach()
if(SKELETONLAB_BUILD_SERVER)
  include(${CMAKE_CURRENT_SOURCE_DIR}/server.cmake)
endif()
