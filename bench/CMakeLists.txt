# Google Benchmarks: each reports ratios against a baseline measured in the same run.
# dynamics_bench times dyson against MuJoCo and is built only when MuJoCo is installed.
include(${PROJECT_SOURCE_DIR}/tests/dynamics/mujoco_dependency.cmake)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "dynamics_bench" AND NOT TARGET dyson_mujoco)
    message(STATUS "MuJoCo not found: not building dynamics_bench")
    continue()
  endif()
  add_executable(${name} ${src} bench_models.cpp)
  target_link_libraries(${name} PRIVATE dyson_dynamics dyson_runtime benchmark::benchmark dyson_warnings)
endforeach()
target_link_libraries(compiler_bench PRIVATE dyson_compiler)
target_include_directories(compiler_bench PRIVATE ${PROJECT_SOURCE_DIR})
# generated_step_bench links the controller `dyson emit` generates from step_controller.dnd.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/step_controller_generated.cpp
  COMMAND dyson emit ${CMAKE_CURRENT_SOURCE_DIR}/step_controller.dnd
          -o ${CMAKE_CURRENT_BINARY_DIR}/step_controller_generated.cpp
  DEPENDS dyson ${CMAKE_CURRENT_SOURCE_DIR}/step_controller.dnd ${PROJECT_SOURCE_DIR}/lib/lljc.dnd
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "dyson emit bench/step_controller.dnd")
target_sources(generated_step_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/step_controller_generated.cpp)
# ... and compiles the same file in process with the JIT.
target_link_libraries(generated_step_bench PRIVATE dyson_jit)
target_compile_definitions(generated_step_bench PRIVATE DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Compiled as `dyson build` compiles generated code.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/step_controller_generated.cpp PROPERTIES
  COMPILE_OPTIONS "${DYSON_GENERATED_CODE_FLAGS}")
# recording_bench links the hopper's controller, emitted from examples/hopper/hopper.dnd.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hopper_generated.cpp
  COMMAND dyson emit ${PROJECT_SOURCE_DIR}/examples/hopper/hopper.dnd
          -o ${CMAKE_CURRENT_BINARY_DIR}/hopper_generated.cpp
  DEPENDS dyson ${PROJECT_SOURCE_DIR}/examples/hopper/hopper.dnd
          ${PROJECT_SOURCE_DIR}/examples/hopper/hopper.urdf
          ${PROJECT_SOURCE_DIR}/examples/hopper/course.json ${PROJECT_SOURCE_DIR}/lib/lljc.dnd
          ${PROJECT_SOURCE_DIR}/lib/blocks.dnd
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "dyson emit examples/hopper/hopper.dnd")
target_sources(recording_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/hopper_generated.cpp)
# jit_bench links it too, against the same network compiled by the JIT.
target_sources(jit_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/hopper_generated.cpp)
target_link_libraries(jit_bench PRIVATE dyson_jit)
target_compile_definitions(jit_bench PRIVATE DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DYSON_EXECUTABLE="$<TARGET_FILE:dyson>")
add_dependencies(jit_bench dyson)
# Generated code is not held to the project's warnings (`dyson build` compiles it without them):
# the hopper's signal `c` shadows a local of the generated reset().
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/hopper_generated.cpp PROPERTIES
  COMPILE_OPTIONS "${DYSON_GENERATED_CODE_FLAGS};-Wno-shadow")
if(TARGET dynamics_bench)
  target_sources(dynamics_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/dynamics/mujoco_model.cpp)
  target_link_libraries(dynamics_bench PRIVATE dyson_mujoco)
  target_compile_definitions(dynamics_bench PRIVATE DYSON_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()
# sweep_bench runs `dyson sweep`'s engine on the hopper, which it compiles as `dyson` would.
target_link_libraries(sweep_bench PRIVATE dyson_compiler dyson_sweep)
target_compile_definitions(sweep_bench PRIVATE DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
