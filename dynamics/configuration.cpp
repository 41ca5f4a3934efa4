#include "dynamics/configuration.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

void configuration_derivative(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v,
                              Eigen::Ref<Eigen::VectorXd> qdot) {
  check_size("configuration_derivative", "q", q.size(), model.nq);
  check_size("configuration_derivative", "v", v.size(), model.nv);
  check_size("configuration_derivative", "qdot", qdot.size(), model.nq);
  for (const Body& body : model.bodies) joint_configuration_derivative(body.joint, q, v, qdot);
}

void integrate_configuration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
                             Eigen::Ref<Eigen::VectorXd> q_out) {
  check_size("integrate_configuration", "q", q.size(), model.nq);
  check_size("integrate_configuration", "v", v.size(), model.nv);
  check_size("integrate_configuration", "q_out", q_out.size(), model.nq);
  // Each joint reads its own slice of q before writing the same slice of q_out, so aliasing is
  // safe.
  for (const Body& body : model.bodies) joint_integrate(body.joint, q, v, dt, q_out);
}

void normalize_configuration(const Model& model, Eigen::Ref<Eigen::VectorXd> q) {
  check_size("normalize_configuration", "q", q.size(), model.nq);
  for (const Body& body : model.bodies) joint_normalize(body.joint, q);
}

Eigen::VectorXd neutral_configuration(const Model& model) {
  Eigen::VectorXd q(model.nq);
  for (const Body& body : model.bodies) joint_neutral(body.joint, q);
  return q;
}

}  // namespace dyson::dynamics
