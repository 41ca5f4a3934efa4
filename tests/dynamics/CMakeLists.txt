# dynamics_tests: cross-checks of the dynamics algorithms (ABA vs RNEA vs CRBA), analytic cases,
# the URDF loader, energy conservation, and the no-allocation guarantee.
add_executable(dynamics_tests
  aba_test.cpp
  allocation_test.cpp
  crba_test.cpp
  energy_test.cpp
  kinematics_test.cpp
  rnea_test.cpp
  spatial_test.cpp
  test_models.cpp
  urdf_loader_test.cpp
)
target_link_libraries(dynamics_tests PRIVATE dyson_dynamics GTest::gtest_main dyson_warnings)
target_compile_definitions(dynamics_tests PRIVATE
  DYSON_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(dynamics_tests)
