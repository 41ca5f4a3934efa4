// The fixed step: semi-implicit Euler and RK4 converge to the same trajectory at orders 1 and 4,
// the CVODE-shaped rhs() agrees with accelerations(), and quaternions stay unit.
#include "dynamics/step.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dynamics/configuration.hpp"

namespace dyson::dynamics {
namespace {

// A pendulum: one revolute joint about y, a 1 kg bob 1 m below it.
Model pendulum() {
  Model model;
  BodySpec spec;
  spec.body_name = "bob";
  spec.joint_name = "hinge";
  spec.type = JointType::revolute;
  spec.axis = Eigen::Vector3d::UnitY();
  spec.inertia.mass = 1.0;
  spec.inertia.com = Eigen::Vector3d(0.0, 0.0, -1.0);
  spec.inertia.inertia_com = 1e-3 * Eigen::Matrix3d::Identity();
  add_body(model, spec);
  return model;
}

// A free-floating body of `mass` with its COM at `com` and principal inertia (0.1, 0.2, 0.3).
Model free_body(double mass, const Eigen::Vector3d& com) {
  Model model;
  BodySpec spec;
  spec.body_name = "body";
  spec.joint_name = "base";
  spec.type = JointType::floating;
  spec.inertia.mass = mass;
  spec.inertia.com = com;
  spec.inertia.inertia_com = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
  add_body(model, spec);
  return model;
}

// q(T) after T / dt steps from q = 1 rad at rest.
double pendulum_angle(IntegratorKind method, double dt, double duration = 1.0) {
  const Model model = pendulum();
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.q[0] = 1.0;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k)
    step(system, workspace, state, Eigen::VectorXd::Zero(1), dt, method);
  return state.q[0];
}

// Halving the step divides Euler's error by 2 and RK4's by 16, against a fine RK4 reference, and
// both approach the same trajectory.
TEST(Step, EulerAndRk4ConvergeAtOrdersOneAndFour) {
  const double reference = pendulum_angle(IntegratorKind::rk4, 1e-4);
  const double e1 = std::abs(pendulum_angle(IntegratorKind::semi_implicit_euler, 2e-3) - reference);
  const double e2 = std::abs(pendulum_angle(IntegratorKind::semi_implicit_euler, 1e-3) - reference);
  const double r1 = std::abs(pendulum_angle(IntegratorKind::rk4, 2e-2) - reference);
  const double r2 = std::abs(pendulum_angle(IntegratorKind::rk4, 1e-2) - reference);
  const double euler_order = std::log2(e1 / e2), rk4_order = std::log2(r1 / r2);
  EXPECT_NEAR(euler_order, 1.0, 0.15);
  EXPECT_NEAR(rk4_order, 4.0, 0.3);
  EXPECT_LT(std::abs(pendulum_angle(IntegratorKind::semi_implicit_euler, 1e-5) - reference), 1e-4);
  RecordProperty("euler_order", std::to_string(euler_order));
  RecordProperty("rk4_order", std::to_string(rk4_order));
}

// rhs() over [q | v] is [configuration_derivative | qdd] at the same state, also for nq != nv.
TEST(Step, RhsIsConfigurationDerivativeAndAccelerations) {
  Model model = free_body(2.0, Eigen::Vector3d(0.1, 0.0, 0.0));
  model.contact_points.push_back({"foot", 0, Eigen::Vector3d(0.0, 0.0, -0.5)});
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.q << 0.0, 0.0, 0.49, std::cos(0.1), std::sin(0.1), 0.0, 0.0;  // foot 1 cm in the ground
  state.v << 0.3, -0.2, 0.1, 0.5, 0.0, -0.4;
  reset_contacts(system, workspace, state);
  Eigen::VectorXd x(13), dx(13), qdot(7);
  x << state.q, state.v;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  rhs(system, workspace, state.contact, tau, 0.0, x.data(), dx.data());
  configuration_derivative(model, state.q, state.v, qdot);
  EXPECT_EQ(dx.head(7), qdot);
  accelerations(system, workspace, state.contact, state.q, state.v, tau);
  EXPECT_EQ(dx.tail(6), workspace.data.qdd);
  EXPECT_TRUE(workspace.contact.points[0].in_contact);
}

// A tumbling free body under RK4 keeps a unit quaternion (normalize_configuration each step).
TEST(Step, Rk4KeepsQuaternionsUnit) {
  const Model model = free_body(1.0, Eigen::Vector3d::Zero());
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.q[2] = 100.0;
  state.v << 3.0, 1.0, -2.0, 0.0, 0.0, 0.0;
  for (int k = 0; k < 1000; ++k) {
    step(system, workspace, state, Eigen::VectorXd::Zero(6), 1e-3, IntegratorKind::rk4);
  }
  EXPECT_NEAR(state.q.segment<4>(3).norm(), 1.0, 1e-14);
}

// The kinematics a step's commit leaves for the next step are reused (KinematicsCache); with the
// cache emptied before every step, a bouncing, tumbling body with contacts follows the same
// trajectory bit for bit, under both integrators. A stale reuse would change it at once.
TEST(Step, ReusedKinematicsGiveTheSameTrajectoryBitForBit) {
  Model model = free_body(2.0, Eigen::Vector3d(0.05, 0.0, 0.0));
  model.contact_points.push_back({"a", 0, Eigen::Vector3d(0.2, 0.0, -0.3)});
  model.contact_points.push_back({"b", 0, Eigen::Vector3d(-0.2, 0.1, -0.3)});
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  for (const IntegratorKind method : {IntegratorKind::semi_implicit_euler, IntegratorKind::rk4}) {
    StepWorkspace reused(system), fresh(system);
    MultibodyState a = make_state(system, reused);
    a.q[2] = 0.35;
    a.v << 2.0, -1.0, 0.5, 0.4, 0.0, -0.3;
    reset_contacts(system, reused, a);
    MultibodyState b = a;
    int touching = 0;
    for (int k = 0; k < 2000; ++k) {
      step(system, reused, a, Eigen::VectorXd::Zero(6), 1e-3, method);
      fresh.kinematics.forget();
      step(system, fresh, b, Eigen::VectorXd::Zero(6), 1e-3, method);
      touching += a.contact.points[0].in_contact || a.contact.points[1].in_contact;
      ASSERT_EQ(a.q, b.q) << "step " << k;
      ASSERT_EQ(a.v, b.v) << "step " << k;
    }
    EXPECT_GT(touching, 100);  // the contacts were exercised
  }
}

// A model without joints (a URDF of one link, welded to the world) steps, both methods: its
// empty q and v are compared by the kinematics cache without touching their null data (found by
// tests/fuzz/urdf_fuzz.cpp: memcmp(nullptr, nullptr, 0) is undefined; UBSan reports it).
TEST(Step, ModelWithoutJointsSteps) {
  Model model;
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  for (const IntegratorKind method : {IntegratorKind::semi_implicit_euler, IntegratorKind::rk4}) {
    StepWorkspace workspace(system);
    MultibodyState state = make_state(system, workspace);
    step(system, workspace, state, Eigen::VectorXd::Zero(0), 1e-3, method);
    step(system, workspace, state, Eigen::VectorXd::Zero(0), 1e-3, method);
    EXPECT_EQ(state.q.size(), 0);
    EXPECT_DOUBLE_EQ(state.t, 2e-3);
  }
}

}  // namespace
}  // namespace dyson::dynamics
