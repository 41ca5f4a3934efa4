# Tests of runtime/, one *_test.cpp per source file pair in the same sub-folder as its source
# (fox/, solver/, plant/, ...), with hand-written test-double networks shared from this folder.

# A simulator linked as `dyson build` links one, around a hand-written network.
add_executable(runtime_test_simulator oscillator_simulator.cpp)
target_link_libraries(runtime_test_simulator PRIVATE dyson_simulator_main dyson_runtime)

add_executable(runtime_tests
  allocation_counter.cpp
  dnd_math_test.cpp
  embedding/controller_test.cpp
  fox/cmac_test.cpp
  fox/eligibility_test.cpp
  fox/fox_settings_test.cpp
  fox/slots_test.cpp
  fox/trace_table_test.cpp
  fox/unit_test.cpp
  output/number_text_test.cpp
  output/trace_writer_test.cpp
  plant/plant_model_test.cpp
  plant/plant_sensors_test.cpp
  recording/base64_test.cpp
  recording/generated_shapes_test.cpp
  recording/mesh_file_test.cpp
  recording/recorder_test.cpp
  recording/scene_test.cpp
  simulation/name_suggestions_test.cpp
  simulation/parameter_overrides_test.cpp
  simulation/run_options_test.cpp
  simulation/simulator_main_test.cpp
  simulation/simulator_test.cpp
  simulation/time_events_test.cpp
  solver/cvode_integrator_test.cpp
  solver/integrator_test.cpp
  training/checkpoint_test.cpp
  training/training_run_test.cpp)
target_link_libraries(runtime_tests PRIVATE dyson_runtime dyson_warnings GTest::gtest_main
                                            CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(runtime_tests PRIVATE
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYSON_TEST_SIMULATOR="$<TARGET_FILE:runtime_test_simulator>")
add_dependencies(runtime_tests runtime_test_simulator)
gtest_discover_tests(runtime_tests)
