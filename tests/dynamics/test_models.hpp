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

// Which joint types a random model mixes in besides revolute and prismatic.
struct JointMix {
  bool floating_base = false;  // body 0 on a floating joint (n counts it)
  bool spherical = false;      // about one joint in three spherical
  // Solid boxes of random size and orientation, whose principal moments obey the triangle
  // inequality, which MuJoCo's compiler demands of every body (a random SPD matrix need not).
  bool box_inertia = false;
  bool random_gravity = false;  // model.gravity uniform in [-10, 10]^3 instead of -9.81 z
};

// n bodies, revolute and prismatic mixed, random axes, placements and inertias. With a floating
// base, body 0 is the root of everything.
Model random_model(int n, Topology topology, std::mt19937& rng, JointMix mix = {});
// URDF text for a random tree of n moving joints plus a few fixed joints (which the loader merges).
// With the mix, the text uses the Dyson extension (<dyson:base>, <dyson:joint type="spherical">).
std::string random_urdf(int n, Topology topology, std::mt19937& rng, JointMix mix = {});
// A random configuration: 1-DOF coordinates uniform in [-scale, scale], quaternions uniform on the
// unit sphere, floating positions uniform in [-scale, scale]^3.
Eigen::VectorXd random_configuration(const Model& model, std::mt19937& rng, double scale = 1.0);
// Uniform in [-1, 1]^size, scaled.
Eigen::VectorXd random_vector(Eigen::Index size, std::mt19937& rng, double scale = 1.0);

// Expects two vectors equal to `tolerance` relative to max(1, |expected|_inf).
::testing::AssertionResult vectors_near(const Eigen::VectorXd& actual,
                                        const Eigen::VectorXd& expected, double tolerance);

}  // namespace dyson::dynamics::testing
