// Passive joint efforts: the limit spring-damper law, friction, a bounce off a limit and a
// Coulomb spin-down against their analytic solutions.
#include "dynamics/joint_forces.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dynamics/contact.hpp"
#include "dynamics/step.hpp"

namespace dyson::dynamics {
namespace {

// One revolute joint about the vertical axis (gravity exerts no torque), rotational inertia
// `inertia` about it.
Model turntable(double inertia, const JointLimit& limit, const JointFriction& friction) {
  Model model;
  BodySpec spec;
  spec.body_name = "disc";
  spec.joint_name = "spin";
  spec.type = JointType::revolute;
  spec.axis = Eigen::Vector3d::UnitZ();
  spec.inertia.mass = 1.0;
  spec.inertia.inertia_com = Eigen::Vector3d(inertia, inertia, inertia).asDiagonal();
  spec.limit = limit;
  spec.friction = friction;
  add_body(model, spec);
  return model;
}

// Inside the limits nothing; beyond them -k e - d v, but never pulling back into the limit.
TEST(JointForces, LimitPushesOnlyBeyondTheLimit) {
  JointLimit limit;
  limit.lower = -0.5;
  limit.upper = 0.8;
  limit.stiffness = 100.0;
  limit.damping = 2.0;
  EXPECT_EQ(joint_limit_force(limit, 0.0, 10.0), 0.0);
  EXPECT_EQ(joint_limit_force(limit, 0.8, 10.0), 0.0);
  EXPECT_EQ(joint_limit_force(limit, -0.5, -10.0), 0.0);
  EXPECT_DOUBLE_EQ(joint_limit_force(limit, 0.9, 0.5), -100.0 * 0.1 - 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(joint_limit_force(limit, 0.9, -3.0), -100.0 * 0.1 + 2.0 * 3.0);
  EXPECT_EQ(joint_limit_force(limit, 0.9, -6.0), 0.0);  // leaving fast: the damper does not pull
  EXPECT_DOUBLE_EQ(joint_limit_force(limit, -0.6, -1.0), 100.0 * 0.1 + 2.0 * 1.0);
  EXPECT_EQ(joint_limit_force(limit, -0.6, 6.0), 0.0);
}

// add_joint_passive_forces sums the limit, -b v and -c tanh(v / v_eps) from the model.
TEST(JointForces, SumsLimitViscousAndCoulombFromTheModel) {
  JointLimit limit;
  limit.upper = 1.0;
  limit.stiffness = 50.0;
  const Model model = turntable(0.1, limit, {0.3, 0.7});
  Eigen::VectorXd tau(1);
  tau << 1.0;
  add_joint_passive_forces(model, Eigen::VectorXd::Constant(1, 1.2),
                           Eigen::VectorXd::Constant(1, 0.004), tau);
  EXPECT_DOUBLE_EQ(tau[0], 1.0 - 50.0 * 0.2 - 0.3 * 0.004 - 0.7 * std::tanh(0.4));
  EXPECT_THROW(add_joint_passive_forces(model, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1),
                                        tau, {0.0}),
               std::invalid_argument);
}

// A joint spinning into an undamped limit spring bounces back at its entry speed, after
// penetrating v sqrt(I / k) (energy conservation) and spending pi sqrt(I / k) beyond the limit.
TEST(JointForces, UndampedLimitBouncesElastically) {
  const double inertia = 0.02, k = 200.0, v0 = 1.5;
  JointLimit limit;
  limit.upper = 0.1;
  limit.stiffness = k;
  const Model model = turntable(inertia, limit, {});
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.v[0] = v0;
  double max_q = 0.0, t_in = -1.0, t_out = -1.0;
  const double dt = 1e-5;
  while (state.t < 0.5) {
    const double q_before = state.q[0];
    step(system, workspace, state, Eigen::VectorXd::Zero(1), dt, IntegratorKind::rk4);
    max_q = std::max(max_q, state.q[0]);
    // Crossing times, interpolated linearly within the step.
    if (q_before <= 0.1 && state.q[0] > 0.1)
      t_in = state.t - dt * (state.q[0] - 0.1) / (state.q[0] - q_before);
    if (q_before > 0.1 && state.q[0] <= 0.1)
      t_out = state.t - dt * (state.q[0] - 0.1) / (state.q[0] - q_before);
  }
  EXPECT_NEAR(max_q - 0.1, v0 * std::sqrt(inertia / k), 1e-6);
  EXPECT_NEAR(t_out - t_in, M_PI * std::sqrt(inertia / k), 1e-6);
  EXPECT_NEAR(state.v[0], -v0, 1e-6);
}

// Coulomb friction stops a spinning joint in I v0 / c (to the regularisation's tolerance,
// I v_eps / c), and the regularised law's own solution t(v) = (I v_eps / c) ln(sinh(v0 / v_eps) /
// sinh(v / v_eps)) is followed to a step.
TEST(JointForces, CoulombFrictionStopsSpinningJointInPredictedTime) {
  const double inertia = 0.02, c = 0.1, v0 = 5.0, v_eps = 0.01;
  const Model model = turntable(inertia, {}, {0.0, c});
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {v_eps}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.v[0] = v0;
  const double dt = 1e-4;
  while (state.v[0] > v_eps) {
    step(system, workspace, state, Eigen::VectorXd::Zero(1), dt, IntegratorKind::rk4);
    ASSERT_LT(state.t, 2.0);
  }
  const double coulomb_stop = inertia * v0 / c;  // 1 s
  // ln sinh(x) = x - ln 2 + ln(1 - exp(-2x)), exact for large x without overflow.
  const auto log_sinh = [](double x) {
    return x - std::log(2.0) + std::log1p(-std::exp(-2.0 * x));
  };
  const double regularised = inertia * v_eps / c * (log_sinh(v0 / v_eps) - log_sinh(1.0));
  EXPECT_NEAR(state.t, regularised, 1.01 * dt);
  EXPECT_NEAR(state.t, coulomb_stop, inertia * v_eps / c);
  // And it stays (nearly) stopped: the friction cannot reverse the motion.
  for (int k = 0; k < 5000; ++k) {
    step(system, workspace, state, Eigen::VectorXd::Zero(1), dt, IntegratorKind::rk4);
  }
  EXPECT_GE(state.v[0], 0.0);
  EXPECT_LT(state.v[0], 0.1 * v_eps);
}

}  // namespace
}  // namespace dyson::dynamics
