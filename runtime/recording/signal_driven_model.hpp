// A URDF drawn from signals, for a network whose plant is written in DND (the cart-pole's
// equations) and so has no rigid-body model of its own: `--record-model cartpole.urdf
// --record-joint cart=x --record-joint pole=theta` poses the model's 1-DOF joints from those
// signals in every frame (forward kinematics only; the URDF plays no part in the simulation).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "runtime/network.hpp"

namespace dyson::dynamics {
struct Model;
struct Data;
}  // namespace dyson::dynamics

namespace dyson::runtime::recording {

class SignalDrivenModel {
 public:
  // Loads the URDF and binds each "JOINT=SIGNAL" (a revolute or prismatic joint, a real or
  // boolean signal of `network`); joints not named stay at their neutral position. Throws
  // RunError naming the option and the nearest names, or the model's error.
  SignalDrivenModel(const std::string& urdf_path, std::span<const std::string> bindings,
                    const Network& network);
  ~SignalDrivenModel();
  SignalDrivenModel(const SignalDrivenModel&) = delete;
  SignalDrivenModel& operator=(const SignalDrivenModel&) = delete;

  const dynamics::Model& model() const { return *model_; }
  const std::string& urdf_path() const { return urdf_path_; }
  // The model posed by the signals' current values: q (nq) and each body's world pose (7 floats,
  // as PlantModel::record_frame). Allocates nothing.
  void pose(double* q, float* bodies);

 private:
  struct Binding {
    int q_index;
    const SignalInfo* signal;
  };
  std::string urdf_path_;
  std::unique_ptr<dynamics::Model> model_;
  std::unique_ptr<dynamics::Data> data_;
  std::vector<double> neutral_q_;
  std::vector<SignalInfo> signals_;
  std::vector<Binding> bindings_;
};

}  // namespace dyson::runtime::recording
