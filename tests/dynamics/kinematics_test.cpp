#include "dynamics/kinematics.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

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
  EXPECT_TRUE(vectors_near(point_position(data, 0, {0, 0, -1}),
                           Eigen::Vector3d(-std::sin(q), 0, -std::cos(q)), 1e-15));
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

}  // namespace
}  // namespace dyson::dynamics
