// Passive joint efforts (thesis section 7.4: "every robot joint had built in spring-plus-damping
// limits on its motion, as well as internal viscous and Coulomb friction"), from the Model's
// Joint::limit and Model::joint_damping / joint_friction (URDF <dynamics> and the Dyson URDF
// extension's <dyson:limit>, <dyson:friction>).
//
//  * Limits (1-DOF joints): beyond a limit a spring-damper pushes back,
//      q > upper: tau = min(0, -k (q - upper) - d v),  q < lower: tau = max(0, -k (q - lower) - d
//      v),
//    and nothing inside [lower, upper]. Like the ground, a limit only pushes: its damper never
//    pulls a joint that is leaving the limit back into it.
//  * Viscous friction: tau = -b v, per velocity coordinate.
//  * Coulomb friction: tau = -c tanh(v / v_eps), per velocity coordinate.
//
// Why a regularised Coulomb law and not stick-slip: it is stateless and smooth, so RK4 keeps its
// order and CVODE can drive the same right-hand side; a true stick phase would need a discrete
// state (or an event) per joint. Its price: under a steady load |tau| < c a joint creeps at
// v = v_eps atanh(|tau| / c) instead of sticking, and near v = 0 it is a damper of coefficient
// c / v_eps, so an explicit step needs about dt < 2 I v_eps / c (I the joint's effective
// inertia). The default v_eps = 0.01 (rad/s or m/s) keeps creep small for the robots' joints at
// a 1 ms step; lower it only together with the step.
#pragma once

#include <Eigen/Core>

#include "dynamics/joint.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

struct JointForceOptions {
  double coulomb_velocity_scale = 0.01;  // v_eps, > 0 (rad/s or m/s)
};

// The limit's effort at (q, v) (zero inside the limits).
double joint_limit_force(const JointLimit& limit, double q, double v);
// -c tanh(v / v_eps).
double coulomb_friction_force(double coulomb, double v, double velocity_scale);

// tau += the passive efforts at (q, v): limits of the 1-DOF joints, viscous and Coulomb friction
// of every velocity coordinate. Sizes: q nq, v and tau nv, else std::invalid_argument; v_eps <= 0
// throws too. Allocates nothing.
void add_joint_passive_forces(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v,
                              Eigen::Ref<Eigen::VectorXd> tau,
                              const JointForceOptions& options = {});

}  // namespace dyson::dynamics
