// A second engine: MuJoCo's unconstrained forward dynamics (mj_forward, contacts and constraints
// disabled) and mass matrix (mj_fullM) against dyson's aba and crba, on random states of random
// chains and branched trees (issue 3: "the same unconstrained joint accelerations to 1e-8").
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "dynamics/aba.hpp"
#include "dynamics/crba.hpp"
#include "dynamics/data.hpp"
#include "dynamics/joint.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/mujoco_model.hpp"

namespace dyson::dynamics::testing {
namespace {

// Small local helpers rather than test_models.hpp's, so that this optional test binary builds
// from its own sources only.
enum class Topology { chain, tree };

Eigen::VectorXd random_vector(Eigen::Index size, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::VectorXd::NullaryExpr(size, [&] { return u(rng); });
}

// |actual - expected|_inf <= tolerance * max(1, |expected|_inf).
::testing::AssertionResult vectors_near(const Eigen::VectorXd& actual,
                                        const Eigen::VectorXd& expected, double tolerance) {
  const double scale = std::max(1.0, expected.lpNorm<Eigen::Infinity>());
  const double error = (actual - expected).lpNorm<Eigen::Infinity>();
  if (error <= tolerance * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "max error " << error << " > " << tolerance << " * " << scale
         << "\n actual:   " << actual.transpose() << "\n expected: " << expected.transpose();
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  Eigen::Vector3d v;
  do v = random_vector(3, rng);
  while (v.norm() < 0.1);
  return v.normalized();
}

// A solid box of random size and orientation: its principal moments satisfy the triangle
// inequality, which MuJoCo's compiler demands of every body (a random SPD matrix need not).
SpatialInertia random_box_inertia(std::mt19937& rng) {
  SpatialInertia inertia;
  inertia.mass = uniform(rng, 0.2, 3.0);
  inertia.com = random_vector(3, rng, 0.3);
  const double a = uniform(rng, 0.05, 0.6), b = uniform(rng, 0.05, 0.6),
               c = uniform(rng, 0.05, 0.6);
  const Eigen::Vector3d principal =
      inertia.mass / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b);
  const Eigen::Matrix3d R = axis_angle_rotation(random_unit(rng), uniform(rng, -3.0, 3.0));
  inertia.inertia_com = R * principal.asDiagonal() * R.transpose();
  return inertia;
}

// Which joint types a random model mixes in besides revolute and prismatic.
struct JointKinds {
  bool spherical = false;
  bool floating_base = false;  // body 0 is a floating base and the root of everything
};

Model random_physical_model(int n, Topology topology, std::mt19937& rng, JointKinds kinds = {}) {
  Model model;
  model.name = "random";
  for (int i = 0; i < n; ++i) {
    BodySpec spec;
    spec.body_name = "body" + std::to_string(i);
    spec.joint_name = "joint" + std::to_string(i);
    const int lowest_parent = kinds.floating_base && i > 0 ? 0 : -1;
    spec.parent = topology == Topology::chain
                      ? i - 1
                      : std::uniform_int_distribution<int>(lowest_parent, i - 1)(rng);
    const auto pick = rng() % 3;
    spec.type = pick == 0 ? JointType::prismatic : JointType::revolute;
    if (kinds.spherical && pick == 1) spec.type = JointType::spherical;
    if (kinds.floating_base && i == 0) spec.type = JointType::floating;
    spec.axis = random_unit(rng);
    spec.X_tree = {axis_angle_rotation(random_unit(rng), uniform(rng, -3.0, 3.0)),
                   random_vector(3, rng, 0.5)};
    spec.inertia = random_box_inertia(rng);
    add_body(model, spec);
  }
  model.gravity = random_vector(3, rng, 10.0);
  return model;
}

// A random configuration: uniform coordinates, with a random unit quaternion (w first) wherever a
// joint has one, so that MuJoCo (which normalises) and dyson see the same rotation.
Eigen::VectorXd random_configuration(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q = random_vector(model.nq, rng, 2.0);
  for (const Body& body : model.bodies) {
    const Joint& joint = body.joint;
    if (!has_quaternion(joint.type)) continue;
    const int at = joint.q_index + (joint.type == JointType::floating ? 3 : 0);
    const Eigen::Quaterniond Q = Eigen::Quaterniond::UnitRandom();  // uses rand(): seed below
    q.segment<4>(at) << Q.w(), Q.x(), Q.y(), Q.z();
  }
  return q;
}

// Compares aba and crba with MuJoCo on `states` random states of `model`.
void expect_same_dynamics(const Model& model, std::mt19937& rng, int states) {
  MujocoModel mujoco(model);
  Data data(model);
  std::srand(static_cast<unsigned>(rng()));  // Eigen's UnitRandom draws from rand()
  ASSERT_EQ(mujoco.model()->nq, model.nq);
  ASSERT_EQ(mujoco.model()->nv, model.nv);
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd q = random_configuration(model, rng);
    const Eigen::VectorXd v = random_vector(model.nv, rng, 2.0);
    const Eigen::VectorXd tau = random_vector(model.nv, rng, 5.0);
    aba(model, data, q, v, tau);
    crba(model, data, q);
    mujoco.set_state(q, v, tau);
    mj_forward(mujoco.model(), mujoco.data());
    EXPECT_TRUE(vectors_near(mujoco.qdd(), data.qdd, 1e-8)) << "state " << s;
    EXPECT_TRUE(vectors_near(mujoco.mass_matrix().reshaped(), data.M.reshaped(), 1e-8))
        << "state " << s;
  }
}

// The generator writes what dyson has: one body per joint, contacts off, the model's gravity.
TEST(MujocoModel, MjcfMatchesTheModelsSize) {
  std::mt19937 rng(7);
  const Model model = random_physical_model(5, Topology::tree, rng);
  MujocoModel mujoco(model);
  EXPECT_EQ(mujoco.model()->nbody, model.num_bodies() + 1);  // + the world
  EXPECT_EQ(mujoco.model()->nq, model.nq);
  EXPECT_EQ(mujoco.model()->nv, model.nv);
  EXPECT_EQ(mujoco.model()->ngeom, 0);
  EXPECT_TRUE(mujoco.model()->opt.disableflags & mjDSBL_CONTACT);
}

// Mass properties survive the trip: MuJoCo's total mass equals dyson's.
TEST(MujocoModel, TotalMassAgrees) {
  std::mt19937 rng(11);
  const Model model = random_physical_model(8, Topology::tree, rng);
  MujocoModel mujoco(model);
  double mass = 0.0;
  for (const Body& body : model.bodies) mass += body.inertia.mass;
  EXPECT_NEAR(mj_getTotalmass(mujoco.model()), mass, 1e-12 * mass);
}

TEST(MujocoCrosscheck, RandomChainsAgreeWithAba) {
  std::mt19937 rng(1);
  for (int n : {1, 2, 3, 7, 12}) {
    SCOPED_TRACE(n);
    expect_same_dynamics(random_physical_model(n, Topology::chain, rng), rng, 10);
  }
}

TEST(MujocoCrosscheck, RandomBranchedTreesAgreeWithAba) {
  std::mt19937 rng(2);
  for (int n : {4, 8, 15, 25}) {
    SCOPED_TRACE(n);
    expect_same_dynamics(random_physical_model(n, Topology::tree, rng), rng, 10);
  }
}

// Ball joints: quaternion w first and angular velocity in the child frame in both engines.
TEST(MujocoCrosscheck, TreesWithSphericalJointsAgreeWithAba) {
  std::mt19937 rng(3);
  for (int n : {1, 3, 8, 15}) {
    SCOPED_TRACE(n);
    expect_same_dynamics(random_physical_model(n, Topology::tree, rng, {.spherical = true}), rng,
                         10);
  }
}

// A floating base: MuJoCo's free joint has [world linear; body angular] velocity, dyson's is
// [angular; linear] in body coordinates; the mapping includes the omega x v acceleration term.
TEST(MujocoCrosscheck, FloatingBaseTreesAgreeWithAba) {
  std::mt19937 rng(4);
  for (int n : {1, 2, 6, 12}) {
    SCOPED_TRACE(n);
    expect_same_dynamics(
        random_physical_model(n, Topology::tree, rng, {.spherical = true, .floating_base = true}),
        rng, 10);
  }
}

Model load_example(const std::string& relative) {
  return load_urdf_file(std::string(DYSON_EXAMPLES_DIR) + "/" + relative);
}

// The hopper of section 7.5.1 (floating base, ball hip, prismatic leg) as shipped.
TEST(MujocoCrosscheck, HopperAgreesWithAba) {
  std::mt19937 rng(5);
  expect_same_dynamics(load_example("hopper/hopper.urdf"), rng, 20);
}

// The biped of figure 7.7. Table 7.2's body inertia breaks the triangle inequality
// (0.9125 + 0.1696 < 1.15625), which MuJoCo's compiler rejects; dyson takes it as given. The
// cross-check uses I_y = I_x + I_z for the body: it tests the algorithms, not the table.
TEST(MujocoCrosscheck, BipedAgreesWithAba) {
  Model model = load_example("biped/biped.urdf");
  Body& body = model.bodies[model.find_body("body")];
  Eigen::Matrix3d& I = body.inertia.inertia_com;
  ASSERT_LT(I(0, 0) + I(2, 2), I(1, 1));
  I(1, 1) = I(0, 0) + I(2, 2);
  body.I = body.inertia.matrix();
  std::mt19937 rng(6);
  expect_same_dynamics(model, rng, 20);
}

}  // namespace
}  // namespace dyson::dynamics::testing
