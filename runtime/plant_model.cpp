#include "runtime/plant_model.hpp"

#include <fmt/format.h>

#include "runtime/run_error.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "dynamics/aba.hpp"
#include "dynamics/data.hpp"
#include "dynamics/model.hpp"
#include "dynamics/urdf_loader.hpp"

namespace dyson::runtime {

namespace {

// A dynamics Model (const after loading) and its Data (all scratch of the algorithms).
class RigidBodyPlant final : public PlantModel {
 public:
  explicit RigidBodyPlant(dynamics::Model model)
      : model_(std::move(model)),
        data_(model_),
        joint_names_(model_.joint_names.begin(), model_.joint_names.end()) {}

  std::size_t num_positions() const override { return static_cast<std::size_t>(model_.nq); }
  std::size_t num_velocities() const override { return static_cast<std::size_t>(model_.nv); }
  std::span<const std::string> joint_names() const override { return joint_names_; }

  void position_derivative(const double* /*q*/, const double* v, double* dqdt) override {
    // Every joint is revolute or prismatic for now, so nq == nv and dq/dt = v.
    std::copy(v, v + model_.nv, dqdt);
  }

  void forward_dynamics(const double* q, const double* v, double* tau, double* qdd) override {
    Eigen::Map<const Eigen::VectorXd> q_map(q, model_.nq);
    Eigen::Map<const Eigen::VectorXd> v_map(v, model_.nv);
    Eigen::Map<Eigen::VectorXd> tau_map(tau, model_.nv);
    // URDF <dynamics damping>: viscous joint damping opposes the joint velocity. Coulomb
    // `friction` is not simulated yet: it is discontinuous at v = 0 and needs events.
    tau_map.array() -= model_.joint_damping.array() * v_map.array();
    dynamics::aba(model_, data_, q_map, v_map, tau_map);
    Eigen::Map<Eigen::VectorXd>(qdd, model_.nv) = data_.qdd;
  }

 private:
  const dynamics::Model model_;
  dynamics::Data data_;
  std::vector<std::string> joint_names_;
};

}  // namespace

std::unique_ptr<PlantModel> load_plant_model(const PlantDescription& plant) {
  dynamics::Model model = dynamics::load_urdf(plant.urdf_text, plant.urdf_path);
  const auto nq = static_cast<std::size_t>(model.nq);
  const auto nv = static_cast<std::size_t>(model.nv);
  if (nq != plant.num_positions || nv != plant.num_velocities) {
    throw RunError(fmt::format(
        "plant '{}': the model from '{}' has nq = {}, nv = {}, but the network was compiled "
        "for nq = {}, nv = {}; rebuild the simulator",
        plant.name, plant.urdf_path, nq, nv, plant.num_positions, plant.num_velocities));
  }
  return std::make_unique<RigidBodyPlant>(std::move(model));
}

}  // namespace dyson::runtime
