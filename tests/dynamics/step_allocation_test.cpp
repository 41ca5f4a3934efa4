// The full step (kinematics, contacts, joint forces, ABA, integration, contact commit) allocates
// nothing (STYLE.md convention 6), counted by allocation_counter.hpp as allocation_test.cpp does
// for the algorithms.
#include <gtest/gtest.h>

#include "dynamics/step.hpp"
#include "tests/dynamics/allocation_counter.hpp"

namespace dyson::dynamics {
namespace {

// A floating box on a ramp with four corner contacts and a limited, rubbing joint: every force
// element is exercised, both integrators, and not one allocation after setup.
TEST(StepAllocation, StepAllocatesNothing) {
  Model model;
  BodySpec base;
  base.body_name = "box";
  base.joint_name = "base";
  base.type = JointType::floating;
  base.inertia.mass = 5.0;
  base.inertia.inertia_com = Eigen::Vector3d(0.1, 0.1, 0.1).asDiagonal();
  add_body(model, base);
  BodySpec arm;
  arm.body_name = "arm";
  arm.joint_name = "elbow";
  arm.parent = 0;
  arm.type = JointType::revolute;
  arm.axis = Eigen::Vector3d::UnitY();
  arm.inertia.mass = 1.0;
  arm.inertia.com = Eigen::Vector3d(0.2, 0.0, 0.0);
  arm.inertia.inertia_com = 0.01 * Eigen::Matrix3d::Identity();
  arm.limit = {-0.1, 0.1, 100.0, 1.0};
  arm.friction = {0.1, 0.2};
  add_body(model, arm);
  for (double sx : {-0.1, 0.1}) {
    for (double sy : {-0.1, 0.1}) model.contact_points.push_back({"c", 0, {sx, sy, -0.1}});
  }
  Terrain terrain;
  terrain.ground.planar_stiffness = 1000.0;
  Ramp ramp;
  ramp.start = {-0.05, -1.0};
  terrain.add_ramp(ramp);
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.q[2] = 0.09;
  state.v << 0.0, 0.0, 0.0, 0.5, 0.0, -0.2, 2.0;
  reset_contacts(system, workspace, state);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(model.nv, 0.1);
  int in_contact = 0;
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    for (int k = 0; k < 200; ++k) {
      step(system, workspace, state, tau, 1e-3,
           k % 2 ? IntegratorKind::rk4 : IntegratorKind::semi_implicit_euler);
      in_contact += state.contact.points[0].in_contact;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(in_contact, 0);
  EXPECT_TRUE(state.q.allFinite());
}

}  // namespace
}  // namespace dyson::dynamics
