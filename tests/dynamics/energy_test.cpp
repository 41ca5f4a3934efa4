#include "dynamics/energy.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dynamics/aba.hpp"
#include "dynamics/urdf_loader.hpp"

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

// Potential energy is m g z of the COM: the pendulum at q = pi/2 has its COM at z = 0.
TEST(Energy, PendulumPotential) {
  const Model model = load_urdf_file(DYSON_EXAMPLES_DIR "/pendulum/pendulum.urdf");
  Data data(model);
  EXPECT_NEAR(potential_energy(model, data, Eigen::VectorXd::Zero(1)), -1.0 * 9.81 * 0.5, 1e-15);
  EXPECT_NEAR(potential_energy(model, data, Eigen::VectorXd::Constant(1, M_PI / 2)), 0.0, 1e-15);
  // T = 1/2 I w^2 with I = 1/3 about the hinge.
  EXPECT_NEAR(
      kinetic_energy(model, data, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 2.0)),
      0.5 / 3.0 * 4.0, 1e-15);
}

}  // namespace
}  // namespace dyson::dynamics
