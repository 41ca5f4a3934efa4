# Tests that keep the documentation true to the code: docs/running.md against `dyson run --help`
# and the training summary the runtime writes; docs/fox.md's complete example, run as written.
add_executable(docs_tests fox_doc_test.cpp running_doc_test.cpp)
target_link_libraries(docs_tests PRIVATE GTest::gtest_main dyson_warnings)
target_include_directories(docs_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(docs_tests PRIVATE
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYSON_EXECUTABLE="$<TARGET_FILE:dyson>"
  DYSON_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  DYSON_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/dyson-cache")
add_dependencies(docs_tests dyson)
gtest_discover_tests(docs_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
