#include "dynamics/energy.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

// Three 1 kg rods of 0.5 m hanging from each other, hinges about y, no damping.
constexpr const char* kTriplePendulum = R"(
<robot name="triple">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 -0.25"/><mass value="1"/>
    <inertia ixx="0.0208" ixy="0" ixz="0" iyy="0.0208" iyz="0" izz="0.001"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0 -0.25"/><mass value="1"/>
    <inertia ixx="0.0208" ixy="0" ixz="0" iyy="0.0208" iyz="0" izz="0.001"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0 0 -0.25"/><mass value="1"/>
    <inertia ixx="0.0208" ixy="0" ixz="0" iyy="0.0208" iyz="0" izz="0.001"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/></joint>
</robot>)";

// A passive triple pendulum integrated by classical RK4 (dt = 1e-4, 10 s) conserves
// kinetic + potential energy to 1e-6 relative: ABA's accelerations are the conservative ones.
TEST(Energy, PassiveTriplePendulumConservesEnergy) {
  const Model model = load_urdf(kTriplePendulum, "triple.urdf");
  ASSERT_EQ(model.nv, 3);
  Data data(model);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd q(3), v(3);
  q << 1.2, -0.5, 0.8;
  v << 0.0, 1.0, -2.0;
  auto energy = [&] {
    return kinetic_energy(model, data, q, v) + potential_energy(model, data, q);
  };
  const double E0 = energy();

  // State x = (q, v), x' = (v, aba(q, v, 0)).
  auto qdd = [&](const Eigen::VectorXd& qs, const Eigen::VectorXd& vs) -> Eigen::VectorXd {
    aba(model, data, qs, vs, tau);
    return data.qdd;
  };
  const double dt = 1e-4;
  double max_drift = 0.0;
  for (int step = 0; step < 100000; ++step) {
    const Eigen::VectorXd k1q = v, k1v = qdd(q, v);
    const Eigen::VectorXd k2q = v + 0.5 * dt * k1v, k2v = qdd(q + 0.5 * dt * k1q, k2q);
    const Eigen::VectorXd k3q = v + 0.5 * dt * k2v, k3v = qdd(q + 0.5 * dt * k2q, k3q);
    const Eigen::VectorXd k4q = v + dt * k3v, k4v = qdd(q + dt * k3q, k4q);
    q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (step % 1000 == 999) max_drift = std::max(max_drift, std::abs(energy() - E0));
  }
  std::ostringstream drift;
  drift << max_drift / std::abs(E0);
  RecordProperty("relative_energy_drift", drift.str());
  EXPECT_LT(max_drift / std::abs(E0), 1e-6) << "E0 = " << E0;
  EXPECT_GT(v.norm(), 0.1);  // it really moved
}

// Integrates a free-floating model without gravity for 10 s by RK4 at dt = 1e-3 (q on the
// manifold: dq/dt from configuration_derivative, quaternions renormalised after each step) and
// returns the largest relative drift of the world-frame spatial momentum and the kinetic energy.
std::pair<double, double> free_flight_drift(const Model& model, Eigen::VectorXd q,
                                            Eigen::VectorXd v) {
  Data data(model);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv);
  const Force h0 = spatial_momentum(model, data, q, v);
  const double T0 = kinetic_energy(model, data, q, v);
  auto qdot = [&](const Eigen::VectorXd& qs, const Eigen::VectorXd& vs) {
    Eigen::VectorXd out(model.nq);
    configuration_derivative(model, qs, vs, out);
    return out;
  };
  auto qdd = [&](const Eigen::VectorXd& qs, const Eigen::VectorXd& vs) -> Eigen::VectorXd {
    aba(model, data, qs, vs, tau);
    return data.qdd;
  };
  const double dt = 1e-3;
  double momentum_drift = 0.0, energy_drift = 0.0;
  for (int step = 0; step < 10000; ++step) {
    const Eigen::VectorXd k1q = qdot(q, v), k1v = qdd(q, v);
    const Eigen::VectorXd q2 = q + 0.5 * dt * k1q, v2 = v + 0.5 * dt * k1v;
    const Eigen::VectorXd k2q = qdot(q2, v2), k2v = qdd(q2, v2);
    const Eigen::VectorXd q3 = q + 0.5 * dt * k2q, v3 = v + 0.5 * dt * k2v;
    const Eigen::VectorXd k3q = qdot(q3, v3), k3v = qdd(q3, v3);
    const Eigen::VectorXd q4 = q + dt * k3q, v4 = v + dt * k3v;
    const Eigen::VectorXd k4q = qdot(q4, v4), k4v = qdd(q4, v4);
    q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    normalize_configuration(model, q);
    if (step % 100 == 99) {
      momentum_drift =
          std::max(momentum_drift, (spatial_momentum(model, data, q, v) - h0).norm() / h0.norm());
      energy_drift = std::max(energy_drift, std::abs(kinetic_energy(model, data, q, v) - T0) / T0);
    }
  }
  return {momentum_drift, energy_drift};
}

// A single free-floating rigid body (tumbling about a non-principal axis) conserves its linear
// and angular momentum and its kinetic energy to 1e-6 relative over 10 s.
TEST(Energy, FreeFloatingBodyConservesMomentumAndEnergy) {
  std::mt19937 rng(31);
  Model model = testing::random_model(1, testing::Topology::chain, rng, {true, false});
  model.gravity.setZero();
  const Eigen::VectorXd q = testing::random_configuration(model, rng);
  const Eigen::VectorXd v = testing::random_vector(model.nv, rng, 2.0);
  const auto [momentum_drift, energy_drift] = free_flight_drift(model, q, v);
  EXPECT_LT(momentum_drift, 1e-6);
  EXPECT_LT(energy_drift, 1e-6);
}

// A free-floating 3-body tree (base, a ball joint and a hinge) conserves them too: the internal
// joint forces cancel.
TEST(Energy, FreeFloatingTreeConservesMomentumAndEnergy) {
  std::mt19937 rng(32);
  Model model;
  for (const JointType type : {JointType::floating, JointType::spherical, JointType::revolute}) {
    BodySpec spec;
    spec.body_name = spec.joint_name = to_string(type);
    spec.parent = model.num_bodies() == 0 ? -1 : 0;
    spec.type = type;
    spec.axis = testing::random_vector(3, rng) + Eigen::Vector3d(0, 0, 2);
    if (type != JointType::floating)
      spec.X_tree = {axis_angle_rotation(Eigen::Vector3d::UnitX(), 0.4),
                     testing::random_vector(3, rng, 0.5)};
    spec.inertia.mass = 1.0 + model.num_bodies();
    spec.inertia.com = testing::random_vector(3, rng, 0.2);
    spec.inertia.inertia_com = Eigen::Vector3d(0.05, 0.08, 0.1).asDiagonal();
    add_body(model, spec);
  }
  model.gravity.setZero();
  ASSERT_EQ(model.nq, 7 + 4 + 1);
  const Eigen::VectorXd q = testing::random_configuration(model, rng);
  const Eigen::VectorXd v = testing::random_vector(model.nv, rng, 2.0);
  const auto [momentum_drift, energy_drift] = free_flight_drift(model, q, v);
  EXPECT_LT(momentum_drift, 1e-6);
  EXPECT_LT(energy_drift, 1e-6);
}

// Potential energy is m g z of the COM: the pendulum at q = pi/2 has its COM at z = 0.
TEST(Energy, PendulumPotential) {
  const Model model = load_urdf_file(DYSON_EXAMPLES_DIR "/pendulum/pendulum.urdf");
  Data data(model);
  // The hinge is 1.5 m above the world origin; the centre of mass 0.5 m from the hinge.
  EXPECT_NEAR(potential_energy(model, data, Eigen::VectorXd::Zero(1)), 1.0 * 9.81 * (1.5 - 0.5),
              1e-14);
  EXPECT_NEAR(potential_energy(model, data, Eigen::VectorXd::Constant(1, M_PI / 2)),
              1.0 * 9.81 * 1.5, 1e-14);
  // T = 1/2 I w^2 with I = 1/3 about the hinge.
  EXPECT_NEAR(
      kinetic_energy(model, data, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 2.0)),
      0.5 / 3.0 * 4.0, 1e-15);
}

}  // namespace
}  // namespace dyson::dynamics
