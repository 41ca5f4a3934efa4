#include "dynamics/energy.hpp"

#include "dynamics/kinematics.hpp"

namespace dyson::dynamics {

double kinetic_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v) {
  forward_kinematics(model, data, q, v);
  double T = 0.0;
  for (int i = 0; i < model.num_bodies(); ++i)
    T += 0.5 * data.v[i].dot(model.bodies[i].I * data.v[i]);
  return T;
}

double potential_energy(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  double V = 0.0;
  for (int i = 0; i < model.num_bodies(); ++i) {
    const SpatialInertia& inertia = model.bodies[i].inertia;
    V -= inertia.mass * model.gravity.dot(data.oMi[i].act(inertia.com));
  }
  return V;
}

Force spatial_momentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v) {
  forward_kinematics(model, data, q, v);
  Force h = Force::Zero();
  for (int i = 0; i < model.num_bodies(); ++i) {
    // body_X_world^T moves a body-coordinate force to world coordinates.
    const Force h_body = model.bodies[i].I * data.v[i];
    h += data.oMi[i].to_transform_from_world().transpose_apply_force(h_body);
  }
  return h;
}

}  // namespace dyson::dynamics
