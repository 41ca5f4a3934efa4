// Random models and states for the dynamics cross-checks, built two ways: programmatically with
// add_body(), and as URDF text fed through the loader (so the loader is exercised too).
#pragma once

#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "dynamics/model.hpp"

namespace dyson::dynamics::testing {

enum class Topology { chain, tree };

// n bodies, revolute and prismatic mixed, random axes, placements and inertias.
Model random_model(int n, Topology topology, std::mt19937& rng);
// URDF text for a random tree of n moving joints plus a few fixed joints (which the loader merges).
std::string random_urdf(int n, Topology topology, std::mt19937& rng);
// Uniform in [-1, 1]^size, scaled.
Eigen::VectorXd random_vector(Eigen::Index size, std::mt19937& rng, double scale = 1.0);

// Expects two vectors equal to `tolerance` relative to max(1, |expected|_inf).
::testing::AssertionResult vectors_near(const Eigen::VectorXd& actual,
                                        const Eigen::VectorXd& expected, double tolerance);

}  // namespace dyson::dynamics::testing
