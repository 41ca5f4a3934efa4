# tests/ mirrors the source tree: one folder per part, one *_test.cpp per source file pair;
# docs/ checks the documentation against the code; install/ the install tree and the Debian
# package; fuzz/ holds the libFuzzer targets, which a fuzz build (DYSON_FUZZ) builds alone.
include(GoogleTest)
set(test_parts dynamics runtime compiler cli docs examples install viewer fuzz)
if(DYSON_FUZZ)
  set(test_parts fuzz)
endif()
foreach(part ${test_parts})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
