// The thesis' two robots as shipped in examples/ (hopper: section 7.5.1; biped: figure 7.7 and
// table 7.2): they load with the URDF extension, have the right degrees of freedom and masses, and
// ABA agrees with RNEA on random states.
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/data.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf_loader.hpp"

namespace dyson::dynamics {
namespace {

Model load_example(const std::string& relative) {
  return load_urdf_file(std::string(DYSON_EXAMPLES_DIR) + "/" + relative);
}

double body_mass(const Model& model, const std::string& name) {
  const int body = model.find_body(name);
  EXPECT_GE(body, 0) << name;
  return body < 0 ? 0.0 : model.bodies[body].inertia.mass;
}

double total_mass(const Model& model) {
  double mass = 0.0;
  for (const Body& body : model.bodies) mass += body.inertia.mass;
  return mass;
}

int count_joints(const Model& model, JointType type) {
  int count = 0;
  for (const Body& body : model.bodies) count += body.joint.type == type;
  return count;
}

// A random configuration with unit quaternions, and random v and tau.
struct State {
  Eigen::VectorXd q, v, tau;
};
State random_state(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](Eigen::Index n, double scale) {
    return Eigen::VectorXd(Eigen::VectorXd::NullaryExpr(n, [&] { return scale * u(rng); }));
  };
  State s{random(model.nq, 1.5), random(model.nv, 2.0), random(model.nv, 20.0)};
  normalize_configuration(model, s.q);
  return s;
}

// RNEA(q, v, ABA(q, v, tau)) == tau on random states.
void expect_aba_inverts_rnea(const Model& model) {
  Data data(model);
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    const State s = random_state(model, rng);
    aba(model, data, s.q, s.v, s.tau);
    const Eigen::VectorXd qdd = data.qdd;
    rnea(model, data, s.q, s.v, qdd);
    const double scale = std::max(1.0, s.tau.lpNorm<Eigen::Infinity>());
    EXPECT_LE((data.tau - s.tau).lpNorm<Eigen::Infinity>(), 1e-10 * scale) << "state " << k;
  }
}

// The hopper: floating body, spherical hip, prismatic leg, four foot contacts.
TEST(RobotModels, HopperLoadsWithItsDegreesOfFreedom) {
  const Model model = load_example("hopper/hopper.urdf");
  EXPECT_EQ(model.base, BaseType::floating);
  EXPECT_EQ(model.nq, 7 + 4 + 1);
  EXPECT_EQ(model.nv, 6 + 3 + 1);
  ASSERT_GE(model.find_joint("hip"), 0);
  EXPECT_EQ(model.bodies[model.find_joint("hip")].joint.type, JointType::spherical);
  ASSERT_GE(model.find_joint("leg_length"), 0);
  EXPECT_EQ(model.bodies[model.find_joint("leg_length")].joint.type, JointType::prismatic);
  EXPECT_EQ(model.contact_points.size(), 4u);
  EXPECT_DOUBLE_EQ(body_mass(model, "body"), 10.0);  // section 7.5.1
  EXPECT_NEAR(total_mass(model), 11.3, 1e-12);
}

TEST(RobotModels, HopperAbaAgreesWithRnea) {
  expect_aba_inverts_rnea(load_example("hopper/hopper.urdf"));
}

// The biped: 18 actuated hinges (figure 7.7) on a floating base, table 7.2's masses.
TEST(RobotModels, BipedLoadsWithFigure77sJoints) {
  const Model model = load_example("biped/biped.urdf");
  EXPECT_EQ(model.base, BaseType::floating);
  EXPECT_EQ(count_joints(model, JointType::revolute), 18);
  EXPECT_EQ(count_joints(model, JointType::floating), 1);
  EXPECT_EQ(model.nv, 18 + 6);
  EXPECT_EQ(model.nq, 18 + 7);
  for (const char* side : {"left_", "right_"}) {
    for (const char* joint : {"hip_main", "hip_side", "hip_twist", "knee", "ankle", "ankle_side",
                              "shoulder_a", "shoulder_b", "elbow"})
      EXPECT_GE(model.find_joint(std::string(side) + joint), 0) << side << joint;
    for (const char* point : {"heel_outer", "heel_inner", "toe_outer", "toe_inner"}) {
      bool found = false;
      for (const ContactPoint& c : model.contact_points)
        found |= c.name == side + std::string(point);
      EXPECT_TRUE(found) << side << point;
    }
  }
  EXPECT_EQ(model.contact_points.size(), 8u);
}

TEST(RobotModels, BipedMassesMatchTable72) {
  const Model model = load_example("biped/biped.urdf");
  EXPECT_DOUBLE_EQ(body_mass(model, "body"), 30.0);
  for (const char* side : {"left_", "right_"}) {
    const std::string s = side;
    EXPECT_DOUBLE_EQ(body_mass(model, s + "upper_leg"), 4.0);
    EXPECT_DOUBLE_EQ(body_mass(model, s + "lower_leg"), 2.5);
    EXPECT_DOUBLE_EQ(body_mass(model, s + "foot"), 0.5);
    EXPECT_DOUBLE_EQ(body_mass(model, s + "shoulder_link"), 1.0);
    EXPECT_DOUBLE_EQ(body_mass(model, s + "upper_arm"), 2.0);
    EXPECT_DOUBLE_EQ(body_mass(model, s + "lower_arm"), 1.5);
  }
  // 30 + 2 (4 + 2.5 + 0.5) + 2 (1 + 2 + 1.5) = 53 kg, plus six 1 g links between hinge axes.
  EXPECT_NEAR(total_mass(model), 53.0 + 6 * 0.001, 1e-12);
  // Table 7.2's body inertia (x, y, z) about the COM, on the body axes.
  const Eigen::Matrix3d I = model.bodies[model.find_body("body")].inertia.inertia_com;
  EXPECT_TRUE(
      I.isApprox(Eigen::Vector3d(0.9125, 1.15625, 0.1696).asDiagonal().toDenseMatrix(), 1e-12));
}

TEST(RobotModels, BipedAbaAgreesWithRnea) {
  expect_aba_inverts_rnea(load_example("biped/biped.urdf"));
}

}  // namespace
}  // namespace dyson::dynamics
