#include "runtime/plant/plant_model.hpp"

#include <fmt/format.h>

#include "runtime/plant/plant_sensors.hpp"
#include "runtime/run_error.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "dynamics/configuration.hpp"
#include "dynamics/contact.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/model.hpp"
#include "dynamics/step.hpp"
#include "dynamics/terrain.hpp"
#include "dynamics/urdf_loader.hpp"
#include "runtime/recording/pose_floats.hpp"

namespace dyson::runtime::plant {

namespace {

// A dynamics Model on a Terrain (both const after loading), its contact model, and the mutable
// rest: the committed ContactState and the step workspace (Data and scratch).
class RigidBodyPlant final : public PlantModel {
 public:
  RigidBodyPlant(dynamics::Model model, const dynamics::Terrain& terrain,
                 const PlantDescription& plant)
      : model_(with_gravity(std::move(model), terrain.gravity)),
        terrain_(terrain),
        contacts_(model_, terrain_.ground),
        system_{model_, terrain_, contacts_, {}},
        workspace_(system_),
        contact_state_(contacts_.make_state()),
        sensors_(model_, contacts_, {plant.measurements, plant.num_measurements}, plant.name),
        joint_names_(model_.joint_names.begin(), model_.joint_names.end()) {}

  std::size_t num_positions() const override { return static_cast<std::size_t>(model_.nq); }
  std::size_t num_velocities() const override { return static_cast<std::size_t>(model_.nv); }
  std::span<const std::string> joint_names() const override { return joint_names_; }

  void position_derivative(const double* q, const double* v, double* dqdt) override {
    dynamics::configuration_derivative(model_, Eigen::Map<const Eigen::VectorXd>(q, model_.nq),
                                       Eigen::Map<const Eigen::VectorXd>(v, model_.nv),
                                       Eigen::Map<Eigen::VectorXd>(dqdt, model_.nq));
  }

  void forward_dynamics(const double* q, const double* v, double* tau, double* qdd) override {
    const Eigen::Map<const Eigen::VectorXd> q_map(q, model_.nq), v_map(v, model_.nv);
    Eigen::Map<Eigen::VectorXd> tau_map(tau, model_.nv);
    // Kinematics, contact forces (into Data::f_ext), passive joint efforts (limits, viscous and
    // Coulomb friction: joint_forces.hpp), ABA.
    dynamics::accelerations(system_, workspace_, contact_state_, q_map, v_map, tau_map);
    tau_map = workspace_.tau;  // actuators + passive, as the interface promises
    Eigen::Map<Eigen::VectorXd>(qdd, model_.nv) = workspace_.data.qdd;
  }

  void neutral_configuration(double* q) const override {
    Eigen::Map<Eigen::VectorXd>(q, model_.nq) = dynamics::neutral_configuration(model_);
  }

  void normalize_configuration(double* q) const override {
    dynamics::normalize_configuration(model_, Eigen::Map<Eigen::VectorXd>(q, model_.nq));
  }

  std::size_t num_measurements() const override { return sensors_.size(); }

  void measure(const double* q, const double* v, double* out) override {
    if (sensors_.size() == 0) return;
    const Eigen::Map<const Eigen::VectorXd> q_map(q, model_.nq), v_map(v, model_.nv);
    // The kinematics are shared with forward_dynamics() at the same stage and with end_step()
    // (the workspace's KinematicsCache): one pass per (q, v).
    dynamics::update_kinematics(system_, workspace_, q_map, v_map);
    dynamics::body_velocities(model_, workspace_.data);
    if (sensors_.needs_contacts()) {
      contacts_.forces(workspace_.data, contact_state_, workspace_.contact);
    }
    sensors_.measure(model_, terrain_, workspace_.data, workspace_.contact, q, out);
  }

  void reset_discrete_state(const double* q, const double* v) override {
    contact_state_.clear();
    end_step(q, v);
  }

  const dynamics::Model* rigid_body_model() const override { return &model_; }
  const dynamics::Terrain* terrain() const override { return &terrain_; }

  void record_frame(const double* q, const double* v, float* bodies, float* contacts) override {
    const Eigen::Map<const Eigen::VectorXd> q_map(q, model_.nq), v_map(v, model_.nv);
    dynamics::update_kinematics(system_, workspace_, q_map, v_map);
    recording::write_pose_floats(workspace_.data, model_.num_bodies(), bodies);
    if (contacts_.num_points() == 0) return;
    contacts_.forces(workspace_.data, contact_state_, workspace_.contact);
    for (int c = 0; c < contacts_.num_points(); ++c) {
      const dynamics::ContactOutput::Point& p = workspace_.contact.points[c];
      const Eigen::Vector3d force = p.normal_force * p.normal + p.planar_force;
      const double state = !p.in_contact ? 0.0 : p.sliding ? 2.0 : 1.0;
      const double values[8] = {p.position.x(), p.position.y(), p.position.z(), state,
                                p.normal_force, force.x(),      force.y(),      force.z()};
      for (int k = 0; k < 8; ++k) contacts[8 * c + k] = static_cast<float>(values[k]);
    }
  }

  void end_step(const double* q, const double* v) override {
    dynamics::commit_contacts(system_, workspace_, Eigen::Map<const Eigen::VectorXd>(q, model_.nq),
                              Eigen::Map<const Eigen::VectorXd>(v, model_.nv), contact_state_);
  }

 private:
  static dynamics::Model with_gravity(dynamics::Model model, double gravity) {
    model.gravity = {0.0, 0.0, -gravity};
    return model;
  }

  const dynamics::Model model_;
  const dynamics::Terrain terrain_;
  const dynamics::ContactModel contacts_;
  const dynamics::MultibodySystem system_;
  dynamics::StepWorkspace workspace_;
  dynamics::ContactState contact_state_;
  const PlantSensors sensors_;
  std::vector<std::string> joint_names_;
};

}  // namespace

std::unique_ptr<PlantModel> load_plant_model(const PlantDescription& plant) {
  if (plant.terrain_text == nullptr) return load_plant_model(plant, dynamics::Terrain());
  const char* source = plant.terrain_path != nullptr ? plant.terrain_path : "terrain";
  try {
    return load_plant_model(plant, dynamics::load_terrain(plant.terrain_text, source));
  } catch (const dynamics::TerrainError& e) {
    throw RunError(fmt::format("plant '{}': {}", plant.name, e.what()));
  }
}

std::unique_ptr<PlantModel> load_plant_model(const PlantDescription& plant,
                                             const dynamics::Terrain& terrain) {
  dynamics::Model model = dynamics::load_urdf(plant.urdf_text, plant.urdf_path);
  const auto nq = static_cast<std::size_t>(model.nq);
  const auto nv = static_cast<std::size_t>(model.nv);
  if (nq != plant.num_positions || nv != plant.num_velocities) {
    throw RunError(fmt::format(
        "plant '{}': the model from '{}' has nq = {}, nv = {}, but the network was compiled "
        "for nq = {}, nv = {}; rebuild the simulator",
        plant.name, plant.urdf_path, nq, nv, plant.num_positions, plant.num_velocities));
  }
  return std::make_unique<RigidBodyPlant>(std::move(model), terrain, plant);
}

}  // namespace dyson::runtime::plant
