# The tests of edit/ and text/ are part of core_base_tests (graph/CMakeLists.txt).
foreach(area graph io mesh ops cgal doc)
  add_subdirectory(${area})
endforeach()
