#include "dynamics/crba.hpp"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "dynamics/energy.hpp"
#include "dynamics/rnea.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::random_model;
using testing::random_vector;
using testing::Topology;
using testing::vectors_near;

// M(q) is symmetric and positive definite on random trees.
TEST(Crba, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(21);
  for (int n : {1, 4, 10}) {
    const Model model = random_model(n, Topology::tree, rng);
    Data data(model);
    crba(model, data, random_vector(model.nq, rng, 3.0));
    EXPECT_LT((data.M - data.M.transpose()).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(data.M).eigenvalues().minCoeff(), 0.0);
  }
}

// The kinetic energy summed over bodies equals 1/2 v^T M v.
TEST(Crba, KineticEnergyIsQuadraticFormOfM) {
  std::mt19937 rng(22);
  const Model model = random_model(9, Topology::tree, rng);
  Data data(model);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random_vector(model.nq, rng, 3.0);
    const Eigen::VectorXd v = random_vector(model.nv, rng, 2.0);
    crba(model, data, q);
    const double quadratic = 0.5 * v.dot(data.M * v);
    EXPECT_NEAR(kinetic_energy(model, data, q, v), quadratic, 1e-12 * (1.0 + quadratic));
  }
}

// M qdd is the acceleration-dependent part of inverse dynamics: RNEA(q, 0, qdd) - RNEA(q, 0, 0).
TEST(Crba, MatchesRneaLinearPart) {
  std::mt19937 rng(23);
  const Model model = random_model(8, Topology::chain, rng);
  Data data(model);
  const Eigen::VectorXd q = random_vector(model.nq, rng, 3.0);
  const Eigen::VectorXd qdd = random_vector(model.nv, rng, 2.0);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
  rnea(model, data, q, zero, qdd);
  const Eigen::VectorXd with_qdd = data.tau;
  rnea(model, data, q, zero, zero);
  const Eigen::VectorXd gravity_only = data.tau;
  crba(model, data, q);
  EXPECT_TRUE(vectors_near(data.M * qdd, with_qdd - gravity_only, 1e-11));
}

}  // namespace
}  // namespace dyson::dynamics
