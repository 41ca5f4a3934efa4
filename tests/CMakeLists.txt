# tests/ mirrors the source tree: one folder per part, one *_test.cpp per source file pair.
include(GoogleTest)
foreach(part dynamics runtime compiler examples viewer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
