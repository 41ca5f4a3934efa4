// The configuration space of a Model: q has nq entries, v has nv, and they differ when the model
// has spherical or floating joints (quaternions, stored w first: (w, x, y, z); see joint.hpp).
// These functions loop over the joints; the per-type work is in joint.cpp.
//
// Integrating a state (q, v) in time: semi-implicit Euler uses integrate_configuration(q, v_next,
// dt) (exact on the manifold); RK4 and other Runge-Kutta methods use configuration_derivative()
// as dq/dt and call normalize_configuration() after each step.
#pragma once

#include <Eigen/Core>

#include "dynamics/model.hpp"

namespace dyson::dynamics {

// qdot = dq/dt (nq entries) for velocity v: v itself for 1-DOF joints, the quaternion rate
// 0.5 Q (x) (0, omega) for quaternions, dp/dt = R v_linear for a floating joint's position.
// Sizes: q nq, v nv, qdot nq, else std::invalid_argument. Allocates nothing.
void configuration_derivative(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v,
                              Eigen::Ref<Eigen::VectorXd> qdot);

// q_out = q moved for time dt along the constant velocity v, exactly on the manifold (exp map):
// the result is the exact solution of dq/dt = configuration_derivative(q, v) with v held fixed.
// q_out may alias q. Sizes: q and q_out nq, v nv. Allocates nothing.
void integrate_configuration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
                             Eigen::Ref<Eigen::VectorXd> q_out);

// Rescales every quaternion in q to unit length (after an RK4 step). Allocates nothing.
void normalize_configuration(const Model& model, Eigen::Ref<Eigen::VectorXd> q);

// The neutral configuration: every 1-DOF coordinate 0, every quaternion the identity (1, 0, 0, 0),
// floating positions 0.
Eigen::VectorXd neutral_configuration(const Model& model);

}  // namespace dyson::dynamics
