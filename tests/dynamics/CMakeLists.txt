# dynamics_tests: cross-checks of the dynamics algorithms (ABA vs RNEA vs CRBA), analytic cases,
# the URDF loader, energy conservation, and the no-allocation guarantee.
add_executable(dynamics_tests
  aba_test.cpp
  allocation_counter.cpp
  allocation_test.cpp
  configuration_test.cpp
  contact_test.cpp
  crba_test.cpp
  energy_test.cpp
  joint_forces_test.cpp
  kinematics_test.cpp
  rnea_test.cpp
  robot_models_test.cpp
  spatial_test.cpp
  step_allocation_test.cpp
  step_test.cpp
  terrain_test.cpp
  test_models.cpp
  urdf_extension_test.cpp
  urdf_loader_test.cpp
)
target_link_libraries(dynamics_tests PRIVATE dyson_dynamics GTest::gtest_main dyson_warnings)
target_compile_definitions(dynamics_tests PRIVATE
  DYSON_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(dynamics_tests)

# The second engine: MuJoCo cross-checks, built only when MuJoCo is installed.
include(${CMAKE_CURRENT_SOURCE_DIR}/mujoco_dependency.cmake)
if(TARGET dyson_mujoco)
  add_executable(dynamics_mujoco_tests mujoco_crosscheck_test.cpp mujoco_model.cpp test_models.cpp)
  target_link_libraries(dynamics_mujoco_tests PRIVATE dyson_dynamics dyson_mujoco GTest::gtest_main
                                                      dyson_warnings)
  target_compile_definitions(dynamics_mujoco_tests PRIVATE
    DYSON_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  gtest_discover_tests(dynamics_mujoco_tests)
endif()
