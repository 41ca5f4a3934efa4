# dyson_dynamics: spatial algebra, the articulated-body model (loaded from URDF), and the
# dynamics algorithms (ABA, RNEA, CRBA) on a const Model and a preallocated Data.
# Dyson's URDF extension (dyson: elements) is read with tinyxml2 (Debian: libtinyxml2-dev).
find_package(tinyxml2 REQUIRED)
add_library(dyson_dynamics SHARED
  aba.cpp
  argument_check.cpp
  configuration.cpp
  contact.cpp
  crba.cpp
  data.cpp
  energy.cpp
  joint.cpp
  joint_forces.cpp
  kinematics.cpp
  model.cpp
  rnea.cpp
  spatial.cpp
  step.cpp
  terrain.cpp
  urdf_extension.cpp
  urdf_loader.cpp
)
target_include_directories(dyson_dynamics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${DYSON_INSTALL_INCLUDEDIR}>)
set_target_properties(dyson_dynamics PROPERTIES EXPORT_NAME dynamics)
target_link_libraries(dyson_dynamics
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 nlohmann_json::nlohmann_json dyson_warnings)
# Catch missing template instantiations (e.g. a forgotten Eigen module header) at library link time;
# not under clang's sanitizers, whose runtime is linked into the executable, not the library.
if(NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND CMAKE_BUILD_TYPE STREQUAL "Sanitize"))
  target_link_options(dyson_dynamics PRIVATE -Wl,--no-undefined)
endif()
