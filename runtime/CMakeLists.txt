# The runtime kernel every generated simulator links: integrator, simulator loop, trace writer,
# parameter overrides, run options; and the simulators' shared main().
# SUNDIALS 6 (Debian: libsundials-dev) for the CVODE integrator; only cvode_integrator.cpp sees it.
find_package(SUNDIALS 6 REQUIRED)

add_library(dyson_runtime SHARED
  checkpoint.cpp
  cvode_integrator.cpp
  fox_cmac.cpp
  fox_slots.cpp
  fox_trace_table.cpp
  fox_unit.cpp
  integrator.cpp
  name_suggestions.cpp
  number_text.cpp
  parameter_overrides.cpp
  plant_measurement.cpp
  plant_model.cpp
  plant_sensors.cpp
  run_command.cpp
  run_options.cpp
  simulator.cpp
  trace_writer.cpp
  training_run.cpp)
# FOX's slot loop is also built for AVX2 on x86-64, chosen at run time (the rest stays baseline
# x86-64); without FMA contraction, so that it rounds as the portable loop does.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(dyson_runtime PRIVATE fox_slots_avx2.cpp)
  set_source_files_properties(fox_slots_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  target_compile_definitions(dyson_runtime PUBLIC DYSON_FOX_AVX2)
endif()
target_include_directories(dyson_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dyson_runtime PUBLIC dyson_dynamics PRIVATE dyson_warnings fmt::fmt CLI11::CLI11)
target_link_libraries(dyson_runtime PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
                                            SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
                                            SUNDIALS::sunnonlinsolfixedpoint)

# main() of a generated simulator; `dyson build` links it with the generated network's .cpp.
add_library(dyson_simulator_main STATIC simulator_main.cpp)
target_link_libraries(dyson_simulator_main PUBLIC dyson_runtime PRIVATE dyson_warnings fmt::fmt
                                                                        CLI11::CLI11)
