#include "dynamics/aba.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "dynamics/crba.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::JointMix;
using testing::random_configuration;
using testing::random_model;
using testing::random_urdf;
using testing::random_vector;
using testing::Topology;
using testing::vectors_near;

// Checks ABA against RNEA (ID(FD(tau)) == tau) and against CRBA + Cholesky on random states.
void cross_check(const Model& model, std::mt19937& rng) {
  Data data(model);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random_configuration(model, rng, 3.0);
    const Eigen::VectorXd v = random_vector(model.nv, rng, 2.0);
    const Eigen::VectorXd tau = random_vector(model.nv, rng, 5.0);
    aba(model, data, q, v, tau);
    const Eigen::VectorXd qdd = data.qdd;

    rnea(model, data, q, v, qdd);
    EXPECT_TRUE(vectors_near(data.tau, tau, 1e-10)) << "rnea(aba(tau)) != tau";

    rnea(model, data, q, v, Eigen::VectorXd::Zero(model.nv));
    const Eigen::VectorXd bias = data.tau;
    crba(model, data, q);
    const Eigen::VectorXd qdd_crba = data.M.llt().solve(tau - bias);
    EXPECT_TRUE(vectors_near(qdd, qdd_crba, 1e-10)) << "aba != M^-1 (tau - bias)";
  }
}

// ABA agrees with RNEA and CRBA on random serial chains built programmatically.
TEST(Aba, MatchesRneaAndCrbaOnRandomChains) {
  std::mt19937 rng(1);
  for (int n : {1, 2, 5, 12}) cross_check(random_model(n, Topology::chain, rng), rng);
}

// ABA agrees with RNEA and CRBA on random branched trees built programmatically.
TEST(Aba, MatchesRneaAndCrbaOnRandomTrees) {
  std::mt19937 rng(2);
  for (int n : {3, 8, 15}) cross_check(random_model(n, Topology::tree, rng), rng);
}

// The same holds for models loaded from URDF text, including fixed joints merged into parents.
TEST(Aba, MatchesRneaAndCrbaOnRandomUrdfModels) {
  std::mt19937 rng(3);
  for (Topology topology : {Topology::chain, Topology::tree}) {
    for (int n : {2, 6, 10}) {
      const Model model = load_urdf(random_urdf(n, topology, rng), "random.urdf");
      ASSERT_EQ(model.nv, n);
      cross_check(model, rng);
    }
  }
}

// ABA agrees with RNEA and CRBA on trees with ball joints (random unit quaternions).
TEST(Aba, MatchesRneaAndCrbaWithSphericalJoints) {
  std::mt19937 rng(5);
  for (Topology topology : {Topology::chain, Topology::tree})
    for (int n : {1, 4, 11}) cross_check(random_model(n, topology, rng, {false, true}), rng);
}

// ABA agrees with RNEA and CRBA on floating-base trees, with and without ball joints.
TEST(Aba, MatchesRneaAndCrbaWithFloatingBase) {
  std::mt19937 rng(6);
  for (Topology topology : {Topology::chain, Topology::tree}) {
    for (int n : {1, 3, 10}) {
      cross_check(random_model(n, topology, rng, {true, false}), rng);
      cross_check(random_model(n, topology, rng, {true, true}), rng);
    }
  }
}

// Hinges and sliders along coordinate axes take ABA's shortcut for S = a column of the identity
// (Data::S_offset) and the transforms' for rx/ry/rz: it agrees with RNEA and CRBA as well.
TEST(Aba, MatchesRneaAndCrbaWithCoordinateAxes) {
  std::mt19937 rng(8);
  for (Topology topology : {Topology::chain, Topology::tree}) {
    for (int n : {1, 4, 12}) {
      Model model = random_model(n, topology, rng, {true, true});
      for (Body& body : model.bodies)
        if (body.joint.nv == 1) body.joint.axis = Eigen::Vector3d::Unit(rng() % 3);
      const Data data(model);
      for (int i = 0; i < model.num_bodies(); ++i) ASSERT_GE(data.S_offset[i], 0) << i;
      cross_check(model, rng);
    }
  }
}

// The same through the URDF extension: <dyson:base type="floating"> and spherical overrides.
TEST(Aba, MatchesRneaAndCrbaOnRandomUrdfModelsWithExtension) {
  std::mt19937 rng(7);
  for (Topology topology : {Topology::chain, Topology::tree}) {
    for (int n : {2, 9}) {
      const Model model = load_urdf(random_urdf(n, topology, rng, {true, true}), "random.urdf");
      ASSERT_EQ(model.bodies[0].joint.type, JointType::floating);
      ASSERT_GT(model.nq, model.nv);
      cross_check(model, rng);
    }
  }
}

// External forces: ABA with f_ext inverts RNEA with the same f_ext, and matches
// M qdd = tau - bias + sum_i J_i^T f_ext_i, where J_i's columns come from forward kinematics
// (the body velocity for a unit velocity in one coordinate).
TEST(Aba, ExternalForcesMatchRneaAndJacobianTranspose) {
  std::mt19937 rng(8);
  for (JointMix mix : {JointMix{false, false}, JointMix{true, true}}) {
    const Model model = random_model(8, Topology::tree, rng, mix);
    Data data(model);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd q = random_configuration(model, rng, 2.0);
      const Eigen::VectorXd v = random_vector(model.nv, rng, 2.0);
      const Eigen::VectorXd tau = random_vector(model.nv, rng, 5.0);
      AlignedVector<Force> f_ext(model.bodies.size());
      for (Force& f : f_ext) f = random_vector(6, rng, 10.0);

      // sum_i J_i^T f_i, column by column of J.
      Eigen::VectorXd generalized = Eigen::VectorXd::Zero(model.nv);
      for (int k = 0; k < model.nv; ++k) {
        forward_kinematics(model, data, q, Eigen::VectorXd::Unit(model.nv, k));
        for (int i = 0; i < model.num_bodies(); ++i) generalized[k] += data.v[i].dot(f_ext[i]);
      }
      for (Force& f : data.f_ext) f.setZero();
      rnea(model, data, q, v, Eigen::VectorXd::Zero(model.nv));
      const Eigen::VectorXd bias = data.tau;
      crba(model, data, q);
      const Eigen::VectorXd qdd_crba = data.M.llt().solve(tau - bias + generalized);

      data.f_ext = f_ext;
      aba(model, data, q, v, tau);
      const Eigen::VectorXd qdd = data.qdd;
      EXPECT_TRUE(vectors_near(qdd, qdd_crba, 1e-10)) << "aba != M^-1 (tau - bias + J^T f)";
      rnea(model, data, q, v, qdd);
      EXPECT_TRUE(vectors_near(data.tau, tau, 1e-10)) << "rnea(aba(tau)) != tau with f_ext";
    }
  }
}

// A rigid pendulum follows I qdd = tau - m g l sin q exactly (m = 1, l = 0.5, I = 1/3).
TEST(Aba, PendulumMatchesClosedForm) {
  const Model model = load_urdf_file(DYSON_EXAMPLES_DIR "/pendulum/pendulum.urdf");
  Data data(model);
  const double m = 1.0, g = 9.81, l = 0.5, I = 1.0 / 3.0;
  for (double q : {0.0, 0.3, -1.2, 2.5}) {
    for (double tau : {0.0, 1.5}) {
      for (double v : {0.0, 4.0}) {  // the velocity must not matter for one hinge
        aba(model, data, Eigen::VectorXd::Constant(1, q), Eigen::VectorXd::Constant(1, v),
            Eigen::VectorXd::Constant(1, tau));
        EXPECT_NEAR(data.qdd[0], (tau - m * g * l * std::sin(q)) / I, 1e-12) << "q = " << q;
      }
    }
  }
}

// A body on a vertical prismatic joint accelerates at tau / m - g.
TEST(Aba, VerticalSliderUnderGravity) {
  const Model model = load_urdf(R"(
    <robot name="slider">
      <link name="base"/>
      <link name="block"><inertial><origin xyz="0.1 0.2 0.3"/><mass value="2.5"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
      <joint name="lift" type="prismatic"><parent link="base"/><child link="block"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="100" velocity="1"/></joint>
    </robot>)",
                                "slider.urdf");
  Data data(model);
  for (double tau : {0.0, 10.0, -3.0}) {
    aba(model, data, Eigen::VectorXd::Constant(1, 0.4), Eigen::VectorXd::Constant(1, 1.0),
        Eigen::VectorXd::Constant(1, tau));
    EXPECT_NEAR(data.qdd[0], tau / 2.5 - 9.81, 1e-12);
  }
}

// Wrong argument sizes are rejected with a message that names the function and argument.
TEST(Aba, RejectsWrongSizes) {
  std::mt19937 rng(4);
  const Model model = random_model(3, Topology::chain, rng);
  Data data(model);
  const Eigen::VectorXd ok = Eigen::VectorXd::Zero(3), bad = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(aba(model, data, bad, ok, ok), std::invalid_argument);
  EXPECT_THROW(aba(model, data, ok, bad, ok), std::invalid_argument);
  try {
    aba(model, data, ok, ok, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("aba: argument 'tau' has size 2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dyson::dynamics
