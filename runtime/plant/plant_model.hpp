// The robot plant as the simulator sees it: forward dynamics of a rigid-body model. This seam
// keeps Eigen and the dynamics library out of the simulator, and lets tests supply a plant.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "runtime/network.hpp"

namespace dyson::dynamics {
class Terrain;  // dynamics/terrain.hpp; declared only, to keep Eigen out of the simulator
struct Model;
}  // namespace dyson::dynamics

namespace dyson::runtime::plant {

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
  // joint efforts are added to it). Ground contact forces come from the plant's discrete contact
  // state as committed by the last end_step(), which this call does not change. Allocates nothing.
  virtual void forward_dynamics(const double* q, const double* v, double* tau, double* qdd) = 0;

  // The plant's discrete state (contact anchors, stick/slip) starts afresh at the initial (q, v):
  // called by Simulator::reset() before the first forward_dynamics() of a run.
  // The model's neutral configuration (identity quaternions, zero joint angles), which the
  // network's initial joint positions are written over.
  virtual void neutral_configuration(double* q) const { std::fill(q, q + num_positions(), 0.0); }
  // Puts q back on the configuration manifold after an integration step (unit quaternions).
  virtual void normalize_configuration(double* /*q*/) const {}

  virtual void reset_discrete_state(const double* /*q*/, const double* /*v*/) {}

  // The measured sensors the network asked for (PlantDescription::measurements), at (q, v) under
  // the committed discrete state: `out` holds num_measurements() values. Allocates nothing.
  virtual std::size_t num_measurements() const { return 0; }
  virtual void measure(const double* /*q*/, const double* /*v*/, double* /*out*/) {}
  // A step to (q, v) was accepted: the discrete state moves on (contact anchors set, dragged or
  // cleared; stick/slip switches). Called once after every step, never inside one. Allocates
  // nothing.
  virtual void end_step(const double* /*q*/, const double* /*v*/) {}

  // For recordings (runtime/recording): the rigid-body model and its terrain, or null for a plant
  // that has none (a test double).
  virtual const dynamics::Model* rigid_body_model() const { return nullptr; }
  virtual const dynamics::Terrain* terrain() const { return nullptr; }
  // At (q, v) under the committed contact state: each body's world pose (7 floats: position,
  // then the rotation as a quaternion x y z w) into `bodies`, each contact point's world
  // position, state (0 free, 1 sticking, 2 sliding), normal force and total force (8 floats)
  // into `contacts` (docs/recording.md). Allocates nothing.
  virtual void record_frame(const double* /*q*/, const double* /*v*/, float* /*bodies*/,
                            float* /*contacts*/) {}
};

// Loads the plant's URDF text with the dynamics library and checks its nq/nv against the counts
// the compiler saw. Throws RunError on a mismatch, dyson::dynamics::ModelError on a bad model.
// The plant stands on the terrain the description embeds, else on the flat ground of table 7.1
// (dynamics::Terrain's default), or on `terrain` when given; the terrain's gravity replaces the
// model's, and the model's contact points touch it. Resolves the description's measurements
// (RunError for names the model does not have).
std::unique_ptr<PlantModel> load_plant_model(const PlantDescription& plant);
std::unique_ptr<PlantModel> load_plant_model(const PlantDescription& plant,
                                             const dynamics::Terrain& terrain);

}  // namespace dyson::runtime::plant
