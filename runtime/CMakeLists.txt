# The runtime kernel every generated simulator links: integrator, simulator loop, trace writer,
# parameter overrides, run options; and the simulators' shared main().
add_library(dyson_runtime SHARED
  integrator.cpp
  name_suggestions.cpp
  number_text.cpp
  parameter_overrides.cpp
  plant_model.cpp
  run_command.cpp
  run_options.cpp
  simulator.cpp
  trace_writer.cpp)
target_include_directories(dyson_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dyson_runtime PRIVATE dyson_warnings fmt::fmt CLI11::CLI11)

# Until dynamics/ lands the runtime builds without it: a network with a plant then fails to run
# with a clear message. Delete the else branch (and the define) once dyson_dynamics always exists.
if(TARGET dyson_dynamics)
  target_link_libraries(dyson_runtime PUBLIC dyson_dynamics)
  set(dyson_runtime_has_dynamics 1)
else()
  message(WARNING "dyson_dynamics is not defined: dyson_runtime is built without plant support")
  set(dyson_runtime_has_dynamics 0)
endif()
target_compile_definitions(dyson_runtime PRIVATE
                           DYSON_RUNTIME_HAS_DYNAMICS=${dyson_runtime_has_dynamics})

# main() of a generated simulator; `dyson build` links it with the generated network's .cpp.
add_library(dyson_simulator_main STATIC simulator_main.cpp)
target_link_libraries(dyson_simulator_main PUBLIC dyson_runtime PRIVATE dyson_warnings fmt::fmt
                                                                        CLI11::CLI11)
target_compile_definitions(dyson_simulator_main PRIVATE
                           DYSON_RUNTIME_HAS_DYNAMICS=${dyson_runtime_has_dynamics})
