# examples_tests: the shipped examples run end to end through `dyson run` (parse, generate, compile,
# simulate, trace) and are checked against analytic physics, never against recorded outputs.
# (iteration_axis_test.cpp: the training scripts' plots, drawn by gnuplot.)
add_executable(examples_tests biped_test.cpp cartpole_test.cpp hopper_test.cpp
                              iteration_axis_test.cpp pendulum_test.cpp recording_test.cpp
                              tutorial_test.cpp)
target_link_libraries(examples_tests PRIVATE dyson_runtime GTest::gtest_main dyson_warnings)
target_compile_definitions(examples_tests PRIVATE
  DYSON_EXECUTABLE="$<TARGET_FILE:dyson>"
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  # Each test's traces and private caches, under the build tree.
  DYSON_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  # The simulator cache the tests share. Every `dyson run` the tests start gets DYSON_CACHE_DIR
  # set explicitly, so the tests never write to $HOME, under ctest or run by hand.
  DYSON_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/dyson-cache")
target_include_directories(examples_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(examples_tests dyson)
# A test's first run compiles a simulator (about a second of g++ each). Under the sanitizers the
# simulators run about 15 times slower: the hopper's 12 learning runs took about 11 minutes for
# 4,993 simulated seconds; since issue 13 they simulate 1,854 s (about 4 minutes, by that ratio).
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  gtest_discover_tests(examples_tests PROPERTIES TIMEOUT 1800)
else()
  gtest_discover_tests(examples_tests PROPERTIES TIMEOUT 300)
endif()
