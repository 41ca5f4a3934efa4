// Hot paths allocate nothing (STYLE.md convention 6). Eigen's dynamic storage goes through
// std::malloc, not operator new, so this executable interposes malloc and friends (glibc's
// __libc_* entry points do the real work) and counts calls while a guard is active. libstdc++'s
// operator new also ends in malloc, so both routes are seen.
#include <atomic>
#include <cstddef>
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
#include "tests/dynamics/test_models.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  count();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
}

namespace dyson::dynamics {
namespace {

// Counts allocations in a scope.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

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
