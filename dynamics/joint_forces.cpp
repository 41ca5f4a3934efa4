#include "dynamics/joint_forces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

double joint_limit_force(const JointLimit& limit, double q, double v) {
  if (q > limit.upper) {
    return std::min(0.0, -limit.stiffness * (q - limit.upper) - limit.damping * v);
  }
  if (q < limit.lower) {
    return std::max(0.0, -limit.stiffness * (q - limit.lower) - limit.damping * v);
  }
  return 0.0;
}

double coulomb_friction_force(double coulomb, double v, double velocity_scale) {
  return -coulomb * std::tanh(v / velocity_scale);
}

void add_joint_passive_forces(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v,
                              Eigen::Ref<Eigen::VectorXd> tau, const JointForceOptions& options) {
  check_size("add_joint_passive_forces", "q", q.size(), model.nq);
  check_size("add_joint_passive_forces", "v", v.size(), model.nv);
  check_size("add_joint_passive_forces", "tau", tau.size(), model.nv);
  check_size("add_joint_passive_forces", "model.joint_damping", model.joint_damping.size(),
             model.nv);
  check_size("add_joint_passive_forces", "model.joint_friction", model.joint_friction.size(),
             model.nv);
  if (!(options.coulomb_velocity_scale > 0.0)) {
    throw std::invalid_argument("add_joint_passive_forces: coulomb_velocity_scale must be > 0");
  }
  for (Eigen::Index k = 0; k < model.nv; ++k) {
    // Most coordinates (a floating base's, an unbraked ball joint's) have neither: skip the tanh.
    const double damping = model.joint_damping[k], friction = model.joint_friction[k];
    if (damping == 0.0 && friction == 0.0) continue;
    tau[k] +=
        -damping * v[k] + coulomb_friction_force(friction, v[k], options.coulomb_velocity_scale);
  }
  for (const Body& body : model.bodies) {
    const Joint& joint = body.joint;
    if (joint.nq != 1 || !joint.limit.enabled()) continue;
    tau[joint.v_index] += joint_limit_force(joint.limit, q[joint.q_index], v[joint.v_index]);
  }
}

}  // namespace dyson::dynamics
