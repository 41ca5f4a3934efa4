#include "runtime/recording/signal_driven_model.hpp"

#include <fmt/format.h>

#include "dynamics/configuration.hpp"
#include "dynamics/data.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/model.hpp"
#include "dynamics/urdf_loader.hpp"
#include "runtime/recording/pose_floats.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/name_suggestions.hpp"

namespace dyson::runtime::recording {

SignalDrivenModel::SignalDrivenModel(const std::string& urdf_path,
                                     std::span<const std::string> bindings, const Network& network)
    : urdf_path_(urdf_path), signals_(network.signals().begin(), network.signals().end()) {
  try {
    model_ = std::make_unique<dynamics::Model>(dynamics::load_urdf_file(urdf_path));
  } catch (const dynamics::ModelError& e) {
    throw RunError(fmt::format("--record-model: {}", e.what()));
  }
  data_ = std::make_unique<dynamics::Data>(*model_);
  const Eigen::VectorXd neutral = dynamics::neutral_configuration(*model_);
  neutral_q_.assign(neutral.data(), neutral.data() + neutral.size());
  std::vector<std::string_view> joint_names(model_->joint_names.begin(), model_->joint_names.end());
  std::vector<std::string_view> signal_names;
  for (const SignalInfo& s : signals_) signal_names.push_back(s.name);
  for (const std::string& binding : bindings) {
    const std::size_t equals = binding.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == binding.size()) {
      throw RunError(fmt::format("--record-joint {}: write JOINT=SIGNAL, e.g. cart=x", binding));
    }
    const std::string joint = binding.substr(0, equals), signal = binding.substr(equals + 1);
    const int index = model_->find_joint(joint);
    if (index < 0) {
      throw RunError(fmt::format("--record-joint {}: '{}' has no joint '{}'{}", binding, urdf_path,
                                 joint, simulation::did_you_mean(joint, joint_names)));
    }
    const dynamics::Joint& j = model_->bodies[index].joint;
    if (j.type != dynamics::JointType::revolute && j.type != dynamics::JointType::prismatic) {
      throw RunError(fmt::format(
          "--record-joint {}: joint '{}' is {}; only revolute and prismatic joints are posed "
          "from signals",
          binding, joint, dynamics::to_string(j.type)));
    }
    const auto found = std::find_if(signals_.begin(), signals_.end(),
                                    [&](const SignalInfo& s) { return signal == s.name; });
    if (found == signals_.end()) {
      throw RunError(fmt::format("--record-joint {}: unknown signal '{}'{}", binding, signal,
                                 simulation::did_you_mean(signal, signal_names)));
    }
    bindings_.push_back({model_->joint_q_index[index], &*found});
  }
}

SignalDrivenModel::~SignalDrivenModel() = default;

void SignalDrivenModel::pose(double* q, float* bodies) {
  std::copy(neutral_q_.begin(), neutral_q_.end(), q);
  for (const Binding& b : bindings_) {
    q[b.q_index] = b.signal->type == SignalType::real ? *static_cast<const double*>(b.signal->value)
                   : *static_cast<const bool*>(b.signal->value) ? 1.0
                                                                : 0.0;
  }
  dynamics::forward_kinematics(*model_, *data_, Eigen::Map<const Eigen::VectorXd>(q, model_->nq));
  write_pose_floats(*data_, model_->num_bodies(), bodies);
}

}  // namespace dyson::runtime::recording
