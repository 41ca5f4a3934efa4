// A second engine: MuJoCo's unconstrained forward dynamics (mj_forward, contacts and constraints
// disabled) and mass matrix (mj_fullM) against dyson's aba and crba, on random states of random
// chains and branched trees (issue 3: "the same unconstrained joint accelerations to 1e-8").
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dynamics/aba.hpp"
#include "dynamics/crba.hpp"
#include "dynamics/data.hpp"
#include "dynamics/joint.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/mujoco_model.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics::testing {
namespace {

// Random models whose bodies MuJoCo accepts (box inertias), under random gravity.
Model random_physical_model(int n, Topology topology, std::mt19937& rng, JointMix mix = {}) {
  mix.box_inertia = true;
  mix.random_gravity = true;
  return random_model(n, topology, rng, mix);
}

// Compares aba and crba with MuJoCo on `states` random states of `model`.
void expect_same_dynamics(const Model& model, std::mt19937& rng, int states) {
  MujocoModel mujoco(model);
  Data data(model);
  ASSERT_EQ(mujoco.model()->nq, model.nq);
  ASSERT_EQ(mujoco.model()->nv, model.nv);
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd q = random_configuration(model, rng, 2.0);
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
        random_physical_model(n, Topology::tree, rng, {.floating_base = true, .spherical = true}),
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
