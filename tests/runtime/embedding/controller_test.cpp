// Controller: a network driven from a caller's loop. The oscillator's RK4 by step() against its
// closed form, parameters and signals by name with their errors, no allocation per step, and
// learned weights through a checkpoint file.
#include "runtime/embedding/controller.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "runtime/run_error.hpp"
#include "tests/runtime/allocation_counter.hpp"
#include "tests/runtime/test_networks.hpp"

namespace dyson::runtime::embedding {
namespace {

using testing::HarmonicOscillator;
using testing::TrainingToy;

// x'' = -omega^2 x from x0 = 2: step() integrates the network's own states, to RK4's accuracy
// (global error ~ dt^4: 1e-4^4 * t is far below 1e-9), and the signals are those at t.
TEST(Controller, StepIntegratesTheNetworksStates) {
  Controller c(std::make_unique<HarmonicOscillator>());
  c.set_parameter("x0", 2.0);
  c.set_parameter("spring.omega", 3.0);
  c.start(1e-3);
  EXPECT_EQ(c.parameter("spring.omega"), 3.0);
  const double* x = c.signal("x");
  const double* a = c.signal("spring.a");
  for (int k = 0; k <= 1000; ++k) c.step(1e-3 * k);
  EXPECT_NEAR(*x, 2.0 * std::cos(3.0), 1e-9);
  EXPECT_NEAR(*a, -9.0 * *x, 1e-12);
  EXPECT_NEAR(c.states()[0], *x, 0.0);
  // start() again: back to x0, the bound parameters unchanged.
  c.start(1e-3);
  c.step(0.0);
  EXPECT_EQ(*x, 2.0);
}

TEST(Controller, NamesAreCheckedWithSuggestions) {
  Controller c(std::make_unique<HarmonicOscillator>());
  c.set_parameter("spring.omgea", 1.0);
  try {
    c.start(1e-3);
    FAIL() << "an unknown parameter was taken";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("spring.omega"), std::string::npos) << e.what();
  }
  Controller d(std::make_unique<HarmonicOscillator>());
  d.start(1e-3);
  EXPECT_THROW(d.signal("spring.b"), RunError);
  EXPECT_THROW(d.boolean_signal("x"), RunError);
  EXPECT_THROW(d.start(0.0), RunError);
  d.step(0.1);
  EXPECT_THROW(d.step(0.1), RunError);  // time must move on
}

TEST(Controller, StepAllocatesNothing) {
  Controller c(std::make_unique<HarmonicOscillator>());
  c.start(1e-3);
  c.step(0.0);
  const std::size_t before = testing::allocation_count();
  for (int k = 1; k <= 100; ++k) c.step(1e-3 * k);
  EXPECT_EQ(testing::allocation_count(), before);
}

// Weights saved from one controller load into another network of the same learners; a
// checkpoint of other learners is refused and changes nothing.
TEST(Controller, WeightsRoundTripThroughACheckpoint) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("controller_test_" + std::to_string(::getpid()) + ".ckpt");
  Controller trained(std::make_unique<TrainingToy>());
  trained.start(1e-3);
  for (int k = 0; k < 50; ++k) trained.step(1e-3 * k);  // learn(): +0.1 per update
  trained.save_weights(file.string());

  auto fresh_network = std::make_unique<TrainingToy>();
  TrainingToy& fresh = *fresh_network;
  Controller loaded(std::move(fresh_network));
  loaded.start(1e-3);
  EXPECT_EQ(loaded.load_weights(file.string()), "");
  EXPECT_NEAR(fresh.learner().weights()[0], 5.0, 1e-12);

  auto other_network = std::make_unique<TrainingToy>(3, "other");
  TrainingToy& other = *other_network;
  Controller refused(std::move(other_network));
  refused.start(1e-3);
  EXPECT_THROW(refused.load_weights(file.string()), RunError);
  EXPECT_EQ(other.learner().weights()[0], 0.0);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace dyson::runtime::embedding
