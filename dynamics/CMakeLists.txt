# dyson_dynamics: spatial algebra, the articulated-body model (loaded from URDF), and the
# dynamics algorithms (ABA, RNEA, CRBA) on a const Model and a preallocated Data.
add_library(dyson_dynamics SHARED
  aba.cpp
  argument_check.cpp
  crba.cpp
  data.cpp
  energy.cpp
  joint.cpp
  kinematics.cpp
  model.cpp
  rnea.cpp
  spatial.cpp
  urdf_loader.cpp
)
target_include_directories(dyson_dynamics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dyson_dynamics
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model dyson_warnings)
# Catch missing template instantiations (e.g. a forgotten Eigen module header) at library link time.
target_link_options(dyson_dynamics PRIVATE -Wl,--no-undefined)
