// The robot plant as the simulator sees it: forward dynamics of a rigid-body model. This seam
// keeps Eigen and the dynamics library out of the simulator, and lets tests supply a plant.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "runtime/network.hpp"

namespace dyson::runtime {

class PlantModel {
 public:
  virtual ~PlantModel() = default;

  virtual std::size_t num_positions() const = 0;   // nq
  virtual std::size_t num_velocities() const = 0;  // nv
  // One name per velocity coordinate, for messages ("plant.<joint>.q").
  virtual std::span<const std::string> joint_names() const = 0;

  // dq/dt from v (nq values). The identity for revolute and prismatic joints; a floating base
  // (nq != nv) will map its angular velocity to a quaternion derivative here.
  virtual void position_derivative(const double* q, const double* v, double* dqdt) = 0;

  // qdd (nv values) from q, v and the actuator efforts tau. May modify tau (the model's passive
  // joint efforts are added to it). Allocates nothing.
  virtual void forward_dynamics(const double* q, const double* v, double* tau, double* qdd) = 0;
};

// Loads the plant's URDF text with the dynamics library and checks its nq/nv against the counts
// the compiler saw. Throws RunError on a mismatch, dyson::dynamics::ModelError on a bad model.
std::unique_ptr<PlantModel> load_plant_model(const PlantDescription& plant);

}  // namespace dyson::runtime
