# Tests of runtime/, one *_test.cpp per source file pair, with hand-written test-double networks.

# A simulator linked as `dyson build` links one, around a hand-written network.
add_executable(runtime_test_simulator oscillator_simulator.cpp)
target_link_libraries(runtime_test_simulator PRIVATE dyson_simulator_main dyson_runtime)

add_executable(runtime_tests
  allocation_counter.cpp
  checkpoint_test.cpp
  cvode_integrator_test.cpp
  fox_cmac_test.cpp
  fox_eligibility_test.cpp
  fox_slots_test.cpp
  fox_trace_table_test.cpp
  fox_unit_test.cpp
  integrator_test.cpp
  name_suggestions_test.cpp
  number_text_test.cpp
  parameter_overrides_test.cpp
  plant_model_test.cpp
  plant_sensors_test.cpp
  run_options_test.cpp
  simulator_main_test.cpp
  simulator_test.cpp
  trace_writer_test.cpp
  training_run_test.cpp)
target_link_libraries(runtime_tests PRIVATE dyson_runtime dyson_warnings GTest::gtest_main
                                            CLI11::CLI11)
target_compile_definitions(runtime_tests PRIVATE
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYSON_TEST_SIMULATOR="$<TARGET_FILE:runtime_test_simulator>")
add_dependencies(runtime_tests runtime_test_simulator)
gtest_discover_tests(runtime_tests)
