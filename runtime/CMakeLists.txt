# The runtime kernel every generated simulator links: integrator, simulator loop, trace writer,
# recordings for the viewer, parameter overrides, run options; and the simulators' shared main().
# SUNDIALS 6 (Debian: libsundials-dev) for the CVODE integrator; only solver/cvode_integrator.cpp
# sees it.
find_package(SUNDIALS 6 REQUIRED)

add_library(dyson_runtime SHARED
  embedding/controller.cpp
  fox/cmac.cpp
  fox/fox_settings.cpp
  fox/slots.cpp
  fox/trace_table.cpp
  fox/unit.cpp
  output/number_text.cpp
  output/trace_writer.cpp
  plant/plant_measurement.cpp
  plant/plant_model.cpp
  plant/plant_sensors.cpp
  recording/base64.cpp
  recording/generated_shapes.cpp
  recording/mesh_file.cpp
  recording/reader.cpp
  recording/recorder.cpp
  recording/scene.cpp
  recording/signal_driven_model.cpp
  recording/writer.cpp
  simulation/name_suggestions.cpp
  simulation/parameter_overrides.cpp
  simulation/run_command.cpp
  simulation/run_options.cpp
  simulation/exit_status.cpp
  simulation/simulator.cpp
  simulation/time_events.cpp
  simulation/stop_request.cpp
  solver/cvode_integrator.cpp
  solver/integrator.cpp
  training/checkpoint.cpp
  training/training_run.cpp)
# FOX's slot loop is also built for AVX2 on x86-64, chosen at run time (the rest stays baseline
# x86-64); without FMA contraction, so that it rounds as the portable loop does.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(dyson_runtime PRIVATE fox/slots_avx2.cpp)
  set_source_files_properties(fox/slots_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  target_compile_definitions(dyson_runtime PUBLIC DYSON_FOX_AVX2)
endif()
target_include_directories(dyson_runtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${DYSON_INSTALL_INCLUDEDIR}>)
# Installed beside libdyson_dynamics.so, which it finds there wherever the prefix is moved.
set_target_properties(dyson_runtime PROPERTIES EXPORT_NAME runtime INSTALL_RPATH "$ORIGIN")
target_link_libraries(dyson_runtime PUBLIC dyson_dynamics PRIVATE dyson_warnings fmt::fmt CLI11::CLI11
                                                               nlohmann_json::nlohmann_json)
target_link_libraries(dyson_runtime PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
                                            SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
                                            SUNDIALS::sunnonlinsolfixedpoint)

# main() of a generated simulator; `dyson build` links it with the generated network's .cpp.
add_library(dyson_simulator_main STATIC simulation/simulator_main.cpp)
target_link_libraries(dyson_simulator_main PUBLIC dyson_runtime PRIVATE dyson_warnings fmt::fmt
                                                                        CLI11::CLI11)
