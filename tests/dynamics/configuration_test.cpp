#include "dynamics/configuration.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "dynamics/kinematics.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::JointMix;
using testing::random_configuration;
using testing::random_model;
using testing::random_vector;
using testing::Topology;
using testing::vectors_near;

// Fine classical RK4 of dq/dt = configuration_derivative(q, v) with v held constant.
Eigen::VectorXd rk4_configuration(const Model& model, Eigen::VectorXd q, const Eigen::VectorXd& v,
                                  double duration, int steps) {
  const double dt = duration / steps;
  Eigen::VectorXd k1(model.nq), k2(model.nq), k3(model.nq), k4(model.nq);
  for (int s = 0; s < steps; ++s) {
    configuration_derivative(model, q, v, k1);
    configuration_derivative(model, q + 0.5 * dt * k1, v, k2);
    configuration_derivative(model, q + 0.5 * dt * k2, v, k3);
    configuration_derivative(model, q + dt * k3, v, k4);
    q += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return q;
}

// integrate_configuration (the exp map) is the exact flow: it matches a fine RK4 of
// configuration_derivative over a large step, with ball joints and a floating base.
TEST(Configuration, IntegrateMatchesRk4OfDerivative) {
  std::mt19937 rng(61);
  const Model model = random_model(6, Topology::tree, rng, {true, true});
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd q = random_configuration(model, rng, 2.0);
    const Eigen::VectorXd v = random_vector(model.nv, rng, 3.0);
    const double duration = 0.7;
    Eigen::VectorXd exact(model.nq);
    integrate_configuration(model, q, v, duration, exact);
    EXPECT_TRUE(vectors_near(exact, rk4_configuration(model, q, v, duration, 2000), 1e-11));
  }
}

// The floating joint's velocity is the body twist in body coordinates: the origin moves at
// R v_linear, and dp/dt (p in the joint frame placed by X_tree) is that velocity.
TEST(Configuration, FloatingBaseVelocityIsBodyTwist) {
  std::mt19937 rng(62);
  const Model model = random_model(1, Topology::chain, rng, {true, false});
  ASSERT_EQ(model.nq, 7);
  ASSERT_EQ(model.nv, 6);
  Data data(model);
  const Eigen::VectorXd q = random_configuration(model, rng, 2.0);
  const Eigen::VectorXd v = random_vector(6, rng, 2.0);
  forward_kinematics(model, data, q, v);
  const Eigen::Vector3d origin_velocity = point_velocity(data, 0, Eigen::Vector3d::Zero());
  Eigen::VectorXd qdot(7);
  configuration_derivative(model, q, v, qdot);
  const Eigen::Matrix3d R_world_jointframe = model.bodies[0].X_tree.E.transpose();
  EXPECT_TRUE(vectors_near(R_world_jointframe * qdot.head<3>(), origin_velocity, 1e-14));
  EXPECT_TRUE(vectors_near(origin_velocity, data.oMi[0].rotation * v.tail<3>(), 1e-14));
}

// d/dt integrate(q, v, t) at t = 0 is configuration_derivative(q, v) (central differences).
TEST(Configuration, DerivativeIsTangentOfIntegrate) {
  std::mt19937 rng(63);
  const Model model = random_model(7, Topology::tree, rng, {true, true});
  const Eigen::VectorXd q = random_configuration(model, rng, 2.0);
  const Eigen::VectorXd v = random_vector(model.nv, rng, 2.0);
  const double h = 1e-6;
  Eigen::VectorXd plus(model.nq), minus(model.nq), qdot(model.nq);
  integrate_configuration(model, q, v, h, plus);
  integrate_configuration(model, q, v, -h, minus);
  configuration_derivative(model, q, v, qdot);
  EXPECT_TRUE(vectors_near(qdot, (plus - minus) / (2 * h), 1e-8));
}

// Quaternion rates are tangent to the unit sphere (Q . dQ/dt = 0), and integration stays unit.
TEST(Configuration, QuaternionsStayUnit) {
  std::mt19937 rng(64);
  const Model model = random_model(5, Topology::chain, rng, {true, true});
  Eigen::VectorXd q = random_configuration(model, rng, 2.0), qdot(model.nq);
  for (int step = 0; step < 1000; ++step) {
    const Eigen::VectorXd v = random_vector(model.nv, rng, 10.0);
    integrate_configuration(model, q, v, 0.05, q);  // aliasing q_out == q is allowed
    configuration_derivative(model, q, v, qdot);
    for (const Body& body : model.bodies) {
      if (!has_quaternion(body.joint.type)) continue;
      const int at = body.joint.q_index + (body.joint.type == JointType::floating ? 3 : 0);
      ASSERT_NEAR(q.segment<4>(at).norm(), 1.0, 1e-14);
    }
  }
  for (const Body& body : model.bodies) {
    if (!has_quaternion(body.joint.type)) continue;
    const int at = body.joint.q_index + (body.joint.type == JointType::floating ? 3 : 0);
    EXPECT_NEAR(q.segment<4>(at).dot(qdot.segment<4>(at)), 0.0, 1e-12);
  }
}

// normalize_configuration rescales quaternions only; the neutral configuration has identity
// quaternions and puts every body frame at its joint frame.
TEST(Configuration, NormalizeAndNeutral) {
  std::mt19937 rng(65);
  const Model model = random_model(6, Topology::tree, rng, {true, true});
  Eigen::VectorXd q = random_configuration(model, rng, 2.0);
  const Eigen::VectorXd unit = q;
  Eigen::VectorXd scaled = q;
  for (const Body& body : model.bodies) {
    const int at = body.joint.q_index + (body.joint.type == JointType::floating ? 3 : 0);
    if (has_quaternion(body.joint.type)) scaled.segment<4>(at) *= 1.7;
  }
  normalize_configuration(model, scaled);
  EXPECT_TRUE(vectors_near(scaled, unit, 1e-15));

  const Eigen::VectorXd neutral = neutral_configuration(model);
  Data data(model);
  forward_kinematics(model, data, neutral);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const Body& body = model.bodies[i];
    const Pose parent = body.parent < 0 ? Pose{} : data.oMi[body.parent];
    const Pose expected = parent * Pose::from_transform(body.X_tree);
    EXPECT_TRUE(vectors_near(data.oMi[i].translation, expected.translation, 1e-14));
    EXPECT_TRUE(vectors_near(data.oMi[i].rotation.reshaped(), expected.rotation.reshaped(), 1e-14));
  }
}

// A revolute and prismatic model integrates as q + v dt.
TEST(Configuration, OneDofJointsAreEuclidean) {
  std::mt19937 rng(66);
  const Model model = random_model(5, Topology::chain, rng);
  const Eigen::VectorXd q = random_configuration(model, rng), v = random_vector(model.nv, rng);
  Eigen::VectorXd out(model.nq), qdot(model.nq);
  integrate_configuration(model, q, v, 0.3, out);
  configuration_derivative(model, q, v, qdot);
  EXPECT_TRUE(vectors_near(out, q + 0.3 * v, 1e-15));
  EXPECT_TRUE(vectors_near(qdot, v, 0.0));
}

// Wrong sizes are rejected.
TEST(Configuration, RejectsWrongSizes) {
  std::mt19937 rng(67);
  const Model model = random_model(2, Topology::chain, rng, {true, true});
  const Eigen::VectorXd q = neutral_configuration(model), v = Eigen::VectorXd::Zero(model.nv);
  Eigen::VectorXd out(model.nq), small(model.nv);
  EXPECT_THROW(configuration_derivative(model, v, v, out), std::invalid_argument);
  EXPECT_THROW(configuration_derivative(model, q, v, small), std::invalid_argument);
  EXPECT_THROW(integrate_configuration(model, q, q, 0.1, out), std::invalid_argument);
  EXPECT_THROW(normalize_configuration(model, small), std::invalid_argument);
}

}  // namespace
}  // namespace dyson::dynamics
