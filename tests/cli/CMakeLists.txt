# Tests of the `dyson` tool's own commands (cli/): `dynamics`, `diff` (trace_compare/), `run --watch`, sweeps (sweep/),
# and showing recordings (view/: the page, the server, movies).
file(GLOB cli_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
add_executable(cli_tests ${cli_test_sources})
# dynamics_command_test.cpp and diff_command_test.cpp test `dyson dynamics` and `dyson diff`,
# which are compiled into the executable.
target_sources(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/dynamics_command.cpp
                                 ${PROJECT_SOURCE_DIR}/cli/diff_command.cpp)
target_link_libraries(cli_tests PRIVATE dyson_compiler dyson_sweep dyson_trace_compare dyson_view CLI11::CLI11
                                        nlohmann_json::nlohmann_json GTest::gtest_main
                                        dyson_warnings)
target_compile_definitions(cli_tests PRIVATE
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYSON_EXECUTABLE="$<TARGET_FILE:dyson>"
  DYSON_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  DYSON_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/dyson-cache")
add_dependencies(cli_tests dyson)
gtest_discover_tests(cli_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
