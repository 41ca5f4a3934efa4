#include "dynamics/rnea.hpp"

#include <random>

#include <gtest/gtest.h>

#include "dynamics/energy.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::random_model;
using testing::random_vector;
using testing::Topology;

// At rest, RNEA's torques are the gradient of the potential energy (finite differences).
TEST(Rnea, StaticTorqueIsPotentialGradient) {
  std::mt19937 rng(11);
  const Model model = random_model(7, Topology::tree, rng);
  Data data(model);
  const Eigen::VectorXd q = random_vector(model.nq, rng, 2.0);
  rnea(model, data, q, Eigen::VectorXd::Zero(model.nv), Eigen::VectorXd::Zero(model.nv));
  const Eigen::VectorXd tau = data.tau;
  const double h = 1e-6;
  for (int k = 0; k < model.nv; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const double dV =
        (potential_energy(model, data, qp) - potential_energy(model, data, qm)) / (2 * h);
    EXPECT_NEAR(tau[k], dV, 1e-6 * (1.0 + std::abs(dV))) << "joint " << k;
  }
}

// Power balance: v . tau(q, v, qdd) == dT/dt + dV/dt along the motion (a property of ID).
TEST(Rnea, PowerEqualsRateOfEnergy) {
  std::mt19937 rng(12);
  const Model model = random_model(6, Topology::chain, rng);
  Data data(model);
  const Eigen::VectorXd q = random_vector(model.nq, rng, 2.0);
  const Eigen::VectorXd v = random_vector(model.nv, rng, 1.0);
  const Eigen::VectorXd qdd = random_vector(model.nv, rng, 1.0);
  rnea(model, data, q, v, qdd);
  const double power = v.dot(data.tau);
  // E(t) along q(t) = q + v t + qdd t^2 / 2, v(t) = v + qdd t; central difference at t = 0.
  const double h = 1e-5;
  auto energy = [&](double t) {
    const Eigen::VectorXd qt = q + v * t + 0.5 * qdd * t * t, vt = v + qdd * t;
    return kinetic_energy(model, data, qt, vt) + potential_energy(model, data, qt);
  };
  EXPECT_NEAR(power, (energy(h) - energy(-h)) / (2 * h), 1e-6 * (1.0 + std::abs(power)));
}

}  // namespace
}  // namespace dyson::dynamics
