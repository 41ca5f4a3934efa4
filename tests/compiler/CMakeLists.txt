# Compiler tests: unit tests per pass, the golden-file harness, and the CLI's view of bad input.
file(GLOB compiler_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
add_executable(compiler_tests ${compiler_test_sources})
# generated_programs_test.cpp draws its programs from the fuzz targets' generator.
target_sources(compiler_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz/dnd_generator.cpp)
target_link_libraries(compiler_tests PRIVATE dyson_compiler dyson_jit CLI11::CLI11
                                             nlohmann_json::nlohmann_json GTest::gtest_main
                                             dyson_warnings)
target_compile_definitions(compiler_tests PRIVATE
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYSON_EXECUTABLE="$<TARGET_FILE:dyson>"
  DYSON_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  DYSON_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/dyson-cache")
add_dependencies(compiler_tests dyson)
gtest_discover_tests(compiler_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

file(GLOB golden_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.dnd)
foreach(file ${golden_files})
  get_filename_component(name ${file} NAME_WE)
  file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${file})
  add_test(NAME cli.check.${name}
           COMMAND ${CMAKE_COMMAND} -DDYSON=$<TARGET_FILE:dyson> -DFILE=${relative}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
endforeach()
