// Hot paths allocate nothing (STYLE.md convention 6): the algorithms after Data's construction.
// The counter (allocation_counter.hpp) interposes malloc; step_allocation_test.cpp checks the step.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/crba.hpp"
#include "dynamics/energy.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/allocation_counter.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::AllocationCounter;

// Where the test's own allocations escape to, so that the compiler cannot elide them (clang
// removes an unused new/delete or malloc/free pair, as C++14 allows).
void* volatile g_escape = nullptr;

// The counter sees operator new, std::vector and Eigen's heap storage, also from inside
// libdyson_dynamics (Data's constructor), so the test below means something.
TEST(Allocation, CounterSeesAllocations) {
  std::mt19937 rng(50);
  const Model model = testing::random_model(3, testing::Topology::chain, rng);
  long in_test = 0, in_library = 0;
  {
    AllocationCounter counter;
    auto* p = new int(3);
    std::vector<double> vec(10);
    Eigen::VectorXd x(100);
    g_escape = p;
    g_escape = vec.data();
    g_escape = x.data();
    in_test = counter.count();
    Data data(model);
    in_library = counter.count() - in_test;
    delete p;
  }
  EXPECT_GE(in_test, 3);
  EXPECT_GT(in_library, 0);
}

// After Data is constructed, aba, rnea, crba, forward kinematics and energies allocate nothing.
TEST(Allocation, AlgorithmsAllocateNothingAfterConstruction) {
  std::mt19937 rng(51);
  const Model model = load_urdf(testing::random_urdf(9, testing::Topology::tree, rng), "t.urdf");
  Data data(model);
  const Eigen::VectorXd q = testing::random_vector(model.nq, rng);
  const Eigen::VectorXd v = testing::random_vector(model.nv, rng);
  const Eigen::VectorXd tau = testing::random_vector(model.nv, rng);
  double sink = 0.0;
  AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    aba(model, data, q, v, tau);
    rnea(model, data, q, v, data.qdd);
    crba(model, data, q);
    forward_kinematics(model, data, q, v);
    sink += kinetic_energy(model, data, q, v) + potential_energy(model, data, q);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The same with ball joints and a floating base, plus the configuration-space operations and the
// point-force helper.
TEST(Allocation, QuaternionJointsAndConfigurationAllocateNothing) {
  std::mt19937 rng(52);
  const Model model = testing::random_model(9, testing::Topology::tree, rng, {true, true});
  Data data(model);
  Eigen::VectorXd q = testing::random_configuration(model, rng);
  const Eigen::VectorXd v = testing::random_vector(model.nv, rng);
  const Eigen::VectorXd tau = testing::random_vector(model.nv, rng);
  Eigen::VectorXd qdot(model.nq);
  double sink = 0.0;
  AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    forward_kinematics(model, data, q, v);
    data.f_ext[3] += world_force_at_point(data, 3, Eigen::Vector3d(0, 0, 1), {1, 2, 3});
    aba(model, data, q, v, tau);
    rnea(model, data, q, v, data.qdd);
    crba(model, data, q);
    configuration_derivative(model, q, v, qdot);
    integrate_configuration(model, q, v, 1e-3, q);
    normalize_configuration(model, q);
    sink += spatial_momentum(model, data, q, v).norm();
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace dyson::dynamics
