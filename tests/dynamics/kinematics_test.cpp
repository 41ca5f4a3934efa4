#include "dynamics/kinematics.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/configuration.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::random_configuration;
using testing::random_model;
using testing::random_vector;
using testing::Topology;
using testing::vectors_near;

// The pendulum's rod end sits at (-sin q, 0, -cos q): q rotates about +y and q = 0 hangs down.
TEST(Kinematics, PendulumTipPosition) {
  const Model model = load_urdf_file(DYSON_EXAMPLES_DIR "/pendulum/pendulum.urdf");
  Data data(model);
  const double q = 0.7;
  forward_kinematics(model, data, Eigen::VectorXd::Constant(1, q));
  // The hinge is 1.5 m above the world origin.
  EXPECT_TRUE(vectors_near(point_position(data, 0, {0, 0, -1}),
                           Eigen::Vector3d(-std::sin(q), 0, 1.5 - std::cos(q)), 1e-15));
}

// joint_transform(joint, q, X_tree) is XJ(q) X_tree, also on the shortcut for coordinate axes,
// and a hinge about x, y or z is the axis-angle rotation's coordinate transform.
TEST(Kinematics, JointTransformTimesTreeIsTheProduct) {
  std::mt19937 rng(45);
  Model model = random_model(12, Topology::chain, rng, {true, true});
  for (int i = 1; i < model.num_bodies(); i += 2)
    if (model.bodies[i].joint.nv == 1) model.bodies[i].joint.axis = Eigen::Vector3d::Unit(i % 3);
  const Eigen::VectorXd q = random_configuration(model, rng, 3.0);
  for (const Body& body : model.bodies) {
    const SpatialTransform XJ = joint_transform(body.joint, q);
    const SpatialTransform expected = XJ * body.X_tree;
    const SpatialTransform actual = joint_transform(body.joint, q, body.X_tree);
    EXPECT_TRUE(actual.E.isApprox(expected.E, 1e-14)) << body.name;
    EXPECT_TRUE(actual.r.isApprox(expected.r, 1e-14) || expected.r.norm() < 1e-14) << body.name;
    if (body.joint.type == JointType::revolute) {
      const Eigen::Matrix3d R = axis_angle_rotation(body.joint.axis, q[body.joint.q_index]);
      EXPECT_TRUE(XJ.E.isApprox(R.transpose(), 1e-14)) << body.name;
    }
  }
}

// A point's world velocity is the time derivative of its world position (finite differences).
TEST(Kinematics, PointVelocityIsDerivativeOfPosition) {
  std::mt19937 rng(41);
  const Model model = random_model(6, Topology::tree, rng);
  Data data(model);
  const Eigen::VectorXd q = random_vector(model.nq, rng, 2.0), v = random_vector(model.nv, rng);
  const Eigen::Vector3d point(0.1, -0.2, 0.3);
  const double h = 1e-6;
  for (int body = 0; body < model.num_bodies(); ++body) {
    forward_kinematics(model, data, q + h * v);
    const Eigen::Vector3d plus = point_position(data, body, point);
    forward_kinematics(model, data, q - h * v);
    const Eigen::Vector3d minus = point_position(data, body, point);
    forward_kinematics(model, data, q, v);
    EXPECT_TRUE(vectors_near(point_velocity(data, body, point), (plus - minus) / (2 * h), 1e-8))
        << "body " << body;
  }
}

// The same with ball joints and a floating base: q moves on the manifold along v.
TEST(Kinematics, PointVelocityIsDerivativeOfPositionWithQuaternions) {
  std::mt19937 rng(42);
  const Model model = random_model(6, Topology::tree, rng, {true, true});
  Data data(model);
  const Eigen::VectorXd q = random_configuration(model, rng, 2.0), v = random_vector(model.nv, rng);
  const Eigen::Vector3d point(-0.3, 0.2, 0.1);
  const double h = 1e-6;
  Eigen::VectorXd q_plus(model.nq), q_minus(model.nq);
  integrate_configuration(model, q, v, h, q_plus);
  integrate_configuration(model, q, v, -h, q_minus);
  for (int body = 0; body < model.num_bodies(); ++body) {
    forward_kinematics(model, data, q_plus);
    const Eigen::Vector3d plus = point_position(data, body, point);
    forward_kinematics(model, data, q_minus);
    const Eigen::Vector3d minus = point_position(data, body, point);
    forward_kinematics(model, data, q, v);
    EXPECT_TRUE(vectors_near(point_velocity(data, body, point), (plus - minus) / (2 * h), 1e-8))
        << "body " << body;
  }
}

// A force applied at a point does the same work as its spatial form on the body: for any motion,
// f_body . v_body == force . (velocity of the point), and both point helpers agree.
TEST(Kinematics, ForceAtPointHasThePowerOfThePointForce) {
  std::mt19937 rng(43);
  const Model model = random_model(5, Topology::tree, rng, {true, true});
  Data data(model);
  const Eigen::VectorXd q = random_configuration(model, rng, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    forward_kinematics(model, data, q, random_vector(model.nv, rng));
    for (int body = 0; body < model.num_bodies(); ++body) {
      const Eigen::Vector3d point_in_body = random_vector(3, rng), force = random_vector(3, rng, 5);
      const Eigen::Vector3d point_world = point_position(data, body, point_in_body);
      const Force f = world_force_at_point(data, body, point_world, force);
      EXPECT_NEAR(f.dot(data.v[body]), force.dot(point_velocity(data, body, point_in_body)), 1e-12);
      EXPECT_TRUE(
          vectors_near(world_force_at_body_point(data, body, point_in_body, force), f, 1e-14));
    }
  }
}

// A force through the body origin has no moment; its linear part is the force in body coordinates.
TEST(Kinematics, ForceAtOriginIsPureForce) {
  std::mt19937 rng(44);
  const Model model = random_model(3, Topology::chain, rng, {true, false});
  Data data(model);
  forward_kinematics(model, data, random_configuration(model, rng, 2.0));
  const Eigen::Vector3d force(1.0, -2.0, 3.0);
  const Force f = world_force_at_point(data, 2, data.oMi[2].translation, force);
  EXPECT_TRUE(vectors_near(f.head<3>(), Eigen::Vector3d::Zero(), 1e-14));
  EXPECT_TRUE(vectors_near(data.oMi[2].rotation * f.tail<3>(), force, 1e-14));
}

}  // namespace
}  // namespace dyson::dynamics
