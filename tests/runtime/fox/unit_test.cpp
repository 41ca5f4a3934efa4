#include "runtime/fox/unit.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <vector>

#include "tests/runtime/allocation_counter.hpp"

namespace dyson::runtime::fox {
namespace {

// One constant input: every step addresses the same n_a weights.
FoxConfig one_input(double alpha2, double beta) {
  FoxConfig config;
  config.inputs = {{0.0, 1.0, 100}};
  config.num_weights = 10000;
  config.dt = 0.01;
  config.time_constant = 0.1;
  config.alpha2 = alpha2;
  config.beta = beta;
  return config;
}

// The reference implementation: every weight's eligibility advanced and trained at every step
// (docs/fox.md's equations, eagerly), to check the unit's lazy bookkeeping against.
class EagerFox {
 public:
  explicit EagerFox(const FoxConfig& config)
      : config_(config),
        cmac_(config.inputs, config.num_association_units, config.num_weights, config.seed),
        filter_(config.profile, config.time_constant, config.dt),
        w_(config.num_weights, 0.0),
        e_(config.num_weights),
        m_(config.num_weights, 0) {}

  double output(const double* y) {
    std::vector<int> q(config_.inputs.size());
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = cmac_.quantise(j, y[j]);
    std::vector<std::uint32_t> idx(config_.num_association_units);
    cmac_.weight_indices(q.data(), idx.data());
    std::fill(m_.begin(), m_.end(), 0);
    raw_ = 0.0;
    for (std::uint32_t w : idx) ++m_[w], raw_ += w_[w];
    x_ = std::clamp(raw_, config_.output_min, config_.output_max);
    return x_;
  }

  void learn(double error, bool gate) {
    double g = config_.gate_trigger == FoxGateTrigger::level
                   ? (gate ? 1.0 : 0.0)
                   : (gate && !previous_ ? 1 / config_.dt : 0);
    previous_ = gate;
    const bool gate_error = config_.gating == FoxGating::error;
    const double r = (gate_error ? g : 1.0) * (config_.alpha2 * error - config_.beta * x_);
    const double alpha1 = config_.alpha1.value_or(0.01 * config_.alpha2);
    for (std::size_t w = 0; w < w_.size(); ++w) {
      w_[w] += config_.dt * (r * e_[w].xi - alpha1 * (raw_ - x_) * m_[w]);
      filter_.advance(e_[w], m_[w] * (gate_error ? 1.0 : g));
    }
  }

  const std::vector<double>& weights() const { return w_; }

 private:
  FoxConfig config_;
  CmacAddressing cmac_;
  EligibilityFilter filter_;
  std::vector<double> w_;
  std::vector<EligibilityState> e_;
  std::vector<int> m_;
  double raw_ = 0.0, x_ = 0.0;
  bool previous_ = false;
};

// Drives a unit and the eager reference with the same wandering inputs, errors and gates.
double max_difference_from_eager(FoxConfig config) {
  FoxUnit unit("f", config);
  EagerFox eager(config);
  double max_weight = 0.0, max_diff = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * config.dt;
    const double y[2] = {0.5 + 0.45 * std::sin(1.3 * t), 0.5 + 0.45 * std::cos(0.7 * t)};
    const double error = std::sin(2.1 * t) + 0.3;
    const bool gate = std::sin(3.0 * t) > -0.3;
    const double u = unit.output(y);
    EXPECT_NEAR(u, eager.output(y), 1e-6 * (1 + std::abs(u)));  // the dropped traces' share
    unit.learn(error, gate);
    eager.learn(error, gate);
  }
  const auto w = unit.weights();
  for (std::size_t i = 0; i < w.size(); ++i) {
    max_weight = std::max(max_weight, std::abs(eager.weights()[i]));
    max_diff = std::max(max_diff, std::abs(w[i] - eager.weights()[i]));
  }
  return max_diff / max_weight;
}

// The lazy per-step bookkeeping gives the eager equations' weights (to the drop threshold), for
// both profiles, both gating modes, edge gates and clamped outputs.
TEST(FoxUnit, LazyTrainingEqualsEagerEquations) {
  FoxConfig config;
  config.inputs = {{0.0, 1.0, 60}, {0.0, 1.0, 40}};
  config.num_association_units = 8;
  config.num_weights = 3000;
  config.dt = 0.005;
  config.time_constant = 0.2;
  config.alpha2 = 0.05;
  config.beta = 0.002;
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
  config.profile = EligibilityProfile::first_order;
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
  config.profile = EligibilityProfile::second_order;
  config.gating = FoxGating::error;
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
  config.gating = FoxGating::eligibility;
  config.gate_trigger = FoxGateTrigger::rising_edge;
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
  config.gate_trigger = FoxGateTrigger::level;
  config.output_min = -0.05;
  config.output_max = 0.05;
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
  config.output_min = -std::numeric_limits<double>::infinity();
  config.output_max = std::numeric_limits<double>::infinity();
  config.num_weights = 40;  // most inputs address some weight twice or more
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
  config.num_association_units = 7;  // an odd number of slots
  config.num_weights = 3000;
  EXPECT_LT(max_difference_from_eager(config), 1e-6);
}

// The addressed weights, kept up to date from the association units whose cell changed (and
// the weights guessed one quantum ahead), are those of CmacAddressing::weight_indices,
// deduplicated in the units' order with their multiplicities: for slow and fast inputs (moves
// of several quanta a step), jumps, the edges of the range, n_a of 20, 7 and 1, and a small
// table where units collide.
TEST(FoxUnit, IncrementalAddressingEqualsWeightIndices) {
  for (int na : {20, 7, 1})
    for (std::size_t nw : {std::size_t{30}, std::size_t{100000}}) {
      FoxConfig config;
      config.inputs = {{-1, 1, 120}, {0, 1, 80}, {-2, 2, 33}, {-1, 1, 200}};
      config.num_association_units = na;
      config.num_weights = nw;
      config.alpha2 = 0.01;
      FoxUnit unit("f", config);
      const CmacAddressing& cmac = unit.addressing();
      for (int k = 0; k < 20000; ++k) {
        const double t = k * 0.001;
        // The last input moves up to 3 quanta a step, both ways.
        double y[4] = {1.1 * std::sin(3.0 * t), 0.5 + 0.6 * std::cos(0.4 * t),
                       2.5 * std::sin(40 * t), 1.2 * std::sin(25 * t)};
        if (k % 1000 == 999) y[1] = 1.0 - y[1];  // a jump
        unit.output(y);
        unit.learn(0.1, k % 50 < 30);
        if (k % 1500 == 0) unit.begin_iteration();
        int q[4];
        for (std::size_t j = 0; j < 4; ++j) q[j] = cmac.quantise(j, y[j]);
        std::vector<std::uint32_t> indices(config.num_association_units);
        cmac.weight_indices(q, indices.data());
        std::vector<std::uint32_t> expected;
        std::vector<int> multiplicity;
        for (std::uint32_t w : indices) {
          const auto at = std::find(expected.begin(), expected.end(), w);
          if (at == expected.end()) {
            expected.push_back(w);
            multiplicity.push_back(1);
          } else {
            ++multiplicity[at - expected.begin()];
          }
        }
        if (k % 1500 == 0) continue;  // begin_iteration cleared them
        ASSERT_TRUE(std::equal(expected.begin(), expected.end(), unit.active_weights().begin(),
                               unit.active_weights().end()))
            << "step " << k << ", n_a = " << na << ", n_w = " << nw;
        ASSERT_TRUE(std::equal(multiplicity.begin(), multiplicity.end(),
                               unit.active_multiplicity().begin(),
                               unit.active_multiplicity().end()))
            << "step " << k << ", n_a = " << na << ", n_w = " << nw;
      }
    }
}

// Weights written through weights() count: the addressed ones are read again before the next
// step, also mid-iteration, as checkpoint loading may do.
TEST(FoxUnit, WeightsWrittenThroughTheSpanAreUsed) {
  FoxUnit unit("f", one_input(0.1, 0.0));
  const double y = 0.5;
  for (int k = 0; k < 50; ++k) unit.output(&y), unit.learn(1.0, true);
  const auto weights = unit.weights();
  std::fill(weights.begin(), weights.end(), 0.25);
  EXPECT_DOUBLE_EQ(unit.output(&y), 20 * 0.25);
  unit.learn(0.0, false);  // no error, no output limiting: r = 0, the weights stay
  EXPECT_DOUBLE_EQ(unit.output(&y), 20 * 0.25);
}

// A first-order plant with delay, x' = (u(t - L) + d - x) / tau, under a constant disturbance
// d: a FOX fed the trial time and the error -x learns the feed-forward u = -d, so that the
// squared tracking error of a trial falls by a large factor over repeated trials.
TEST(FoxUnit, LearnsToCancelTheErrorOfAFirstOrderPlantWithDelay) {
  const double tau = 0.2, delay = 0.1, d = 1.0, trial = 10.0;
  FoxConfig config;
  config.inputs = {{0.0, trial, 200}};
  config.num_weights = 10000;
  config.dt = 0.01;
  config.time_constant = tau + delay;  // the plant's impulse response peaks near there
  config.alpha2 = 0.05;
  FoxUnit unit("f", config);
  const int steps = static_cast<int>(trial / config.dt), lag = static_cast<int>(delay / config.dt);
  const double decay = std::exp(-config.dt / tau);
  std::vector<double> cost;
  for (int iteration = 0; iteration < 30; ++iteration) {
    unit.begin_iteration();
    std::deque<double> pipe(lag, 0.0);  // the transport delay
    double x = 0.0, sum = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double t = k * config.dt;
      const double u = unit.output(&t);
      unit.learn(-x, true);
      pipe.push_back(u);
      const double u_delayed = pipe.front();
      pipe.pop_front();
      x = decay * x + (1 - decay) * (u_delayed + d);  // exact for u held over the step
      sum += x * x * config.dt;
    }
    cost.push_back(sum);
  }
  EXPECT_GT(cost.front(), 5.0);  // untrained: x settles at d
  EXPECT_LT(cost.back(), cost.front() / 100)
      << "first " << cost.front() << ", last " << cost.back();
}

// Output limiting: under a persistent error e the output settles at alpha2 e / beta (the
// equilibrium of x' = n_a (alpha2 e - beta x)) and never exceeds it; without beta it grows
// without bound.
TEST(FoxUnit, OutputStaysBoundedUnderPersistentErrorWithOutputLimiting) {
  const double y = 0.5;
  FoxUnit limited("f", one_input(0.01, 0.001)), unlimited("g", one_input(0.01, 0.0));
  double peak = 0.0;
  for (int k = 0; k < 50000; ++k) {  // 500 s, ten times 1 / (n_a beta)
    peak = std::max(peak, limited.output(&y));
    limited.learn(1.0, true);
    unlimited.output(&y);
    unlimited.learn(1.0, true);
  }
  EXPECT_NEAR(limited.output(&y), 10.0, 0.01);
  EXPECT_LE(peak, 10.0 + 1e-9);
  EXPECT_GT(unlimited.output(&y), 90.0);  // n_a alpha2 e t = 100 at 500 s
}

// Overshoot learning: a reference step the clamped output cannot follow leaves a persistent
// error; without alpha1 the unclamped sum of weights winds up without bound, with table 7.5's
// alpha1 = 0.01 alpha2 it settles where n_a (alpha2 e - alpha1 (raw - max)) = 0, and the output
// comes off the limit soon after the reference steps back.
TEST(FoxUnit, NoUnboundedGrowthAfterAReferenceStepWithOvershootLearning) {
  FoxConfig config = one_input(0.05, 0.0);
  config.output_min = -1.0;
  config.output_max = 1.0;
  FoxConfig windup = config;
  windup.alpha1 = 0.0;
  FoxUnit unit("f", config), wound("g", windup);
  const double y = 0.5, tau = 0.2, decay = std::exp(-config.dt / tau);
  double x = 0.0, x_wound = 0.0, peak_raw = 0.0;
  for (int k = 0; k < 100000; ++k) {  // the reference steps to 2 at t = 5 s, for 1000 s
    const double reference = k * config.dt < 5.0 ? 0.0 : 2.0;
    const double u = unit.output(&y), u_wound = wound.output(&y);
    unit.learn(reference - x, true);
    wound.learn(reference - x_wound, true);
    x = decay * x + (1 - decay) * u;
    x_wound = decay * x_wound + (1 - decay) * u_wound;
    peak_raw = std::max(peak_raw, unit.unlimited_output());
  }
  const double equilibrium = 1.0 + 100.0 * (2.0 - 1.0);  // max + (alpha2 / alpha1) e
  EXPECT_NEAR(unit.unlimited_output(), equilibrium, 0.01 * equilibrium);
  EXPECT_LE(peak_raw, equilibrium * 1.001);
  EXPECT_GT(wound.unlimited_output(), 5 * equilibrium);
  // The reference steps back to 0: the bounded unit unwinds in ~ (raw - max) / (n_a alpha2) s.
  int steps_to_unwind = 0;
  while (unit.output(&y) >= 1.0 && steps_to_unwind < 100000) {
    unit.learn(-x, true);
    x = decay * x + (1 - decay) * unit.output(&y);
    ++steps_to_unwind;
  }
  EXPECT_LT(steps_to_unwind * config.dt, 150.0);
}

// A rising-edge gate injects a unit impulse: under a constant error e the addressed weights
// each gain alpha2 e (the profile's unit area), whatever dt is.
TEST(FoxUnit, EdgeTriggeredGateGivesUnitAreaEligibility) {
  for (double dt : {0.001, 0.01}) {
    FoxConfig config = one_input(1.0, 0.0);
    config.dt = dt;
    config.gate_trigger = FoxGateTrigger::rising_edge;
    FoxUnit unit("f", config);
    const double y = 0.5;
    for (int k = 0; k * dt < 40 * config.time_constant; ++k) {
      unit.output(&y);
      unit.learn(1.0, true);  // true throughout: only the first step is an edge
    }
    EXPECT_NEAR(unit.output(&y), 20.0, 1e-5) << "dt = " << dt;
  }
}

// Gating the error: a closed gate stops training, even with eligible weights.
TEST(FoxUnit, ErrorGatingStopsTrainingWhileClosed) {
  FoxConfig config = one_input(0.1, 0.0);
  config.gating = FoxGating::error;
  FoxUnit unit("f", config);
  const double y = 0.5;
  for (int k = 0; k < 500; ++k) unit.output(&y), unit.learn(1.0, false);
  EXPECT_EQ(unit.output(&y), 0.0);
  EXPECT_GT(unit.eligibility(unit.active_weights()[0]), 0.99);  // driven regardless of the gate
  for (int k = 0; k < 500; ++k) unit.output(&y), unit.learn(1.0, true);
  EXPECT_GT(unit.output(&y), 0.0);
}

// Sample and hold: the output and the addressed weights change only when sampled.
TEST(FoxUnit, SampleAndHoldHoldsTheOutputAndItsWeights) {
  FoxConfig config = one_input(0.1, 0.0);
  config.sample_and_hold = true;
  FoxUnit unit("f", config);
  const double a = 0.2, b = 0.8;
  EXPECT_EQ(unit.output(&a, false), 0.0);  // the first call of an iteration samples
  const std::vector<std::uint32_t> held(unit.active_weights().begin(), unit.active_weights().end());
  for (int k = 0; k < 300; ++k) {
    EXPECT_EQ(unit.output(&b, false), 0.0);  // held, although its weights learn
    unit.learn(1.0, true);
  }
  EXPECT_TRUE(std::equal(held.begin(), held.end(), unit.active_weights().begin()));
  const double at_a = unit.output(&a, true);
  EXPECT_GT(at_a, 0.0);                   // the weights of the held cells learned
  EXPECT_EQ(unit.output(&b, true), 0.0);  // b's cells did not
}

// begin_iteration keeps the weights and clears the eligibilities.
TEST(FoxUnit, BeginIterationKeepsWeightsAndClearsEligibility) {
  FoxUnit unit("f", one_input(0.1, 0.0));
  const double y = 0.5;
  for (int k = 0; k < 100; ++k) unit.output(&y), unit.learn(1.0, true);
  const double learned = unit.output(&y);
  unit.begin_iteration();
  EXPECT_EQ(unit.num_traced(), 0u);
  EXPECT_EQ(unit.output(&y), learned);  // the addressed weights are always up to date
  unit.set_learning(false);
  const double frozen = unit.output(&y);
  for (int k = 0; k < 100; ++k) unit.output(&y), unit.learn(1.0, true);
  EXPECT_EQ(unit.output(&y), frozen);
}

// output() and learn() allocate nothing, also while traces start, decay and are dropped.
TEST(FoxUnit, StepAllocatesNothing) {
  FoxConfig config;
  config.inputs = {{-1, 1, 100}, {-1, 1, 100}, {0, 1, 80}};
  config.num_weights = 100000;
  config.dt = 0.001;
  config.time_constant = 0.05;
  config.alpha2 = 0.01;
  config.beta = 1e-4;
  config.output_min = -0.5;
  config.output_max = 0.5;
  FoxUnit unit("f", config);
  const std::size_t before = testing::allocation_count();
  for (int k = 0; k < 20000; ++k) {
    const double t = k * config.dt;
    const double y[3] = {std::sin(4.7 * t), std::cos(4.7 * t), 0.5 + 0.4 * std::sin(0.3 * t)};
    unit.output(y);
    unit.learn(std::sin(t), std::sin(9.0 * t) > 0);
  }
  EXPECT_EQ(testing::allocation_count(), before);
}

// The same seed gives bit-identical weights; another seed gives others.
TEST(FoxUnit, IdenticalSeedsGiveIdenticalWeights) {
  auto run = [](std::uint64_t seed) {
    FoxConfig config;
    config.inputs = {{-1, 1, 100}, {-1, 1, 100}};
    config.num_weights = 5000;
    config.alpha2 = 0.01;
    config.seed = seed;
    FoxUnit unit("f", config);
    for (int k = 0; k < 5000; ++k) {
      const double t = k * config.dt, y[2] = {std::sin(3 * t), std::cos(2 * t)};
      unit.output(y);
      unit.learn(std::cos(5 * t), true);
    }
    const auto w = unit.weights();
    return std::vector<double>(w.begin(), w.end());
  };
  const auto a = run(42), b = run(42), c = run(43);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(a, c);
}

// A bad configuration is refused with the unit's name.
TEST(FoxUnit, RefusesABadConfiguration) {
  FoxConfig config = one_input(0.1, 0.0);
  config.time_constant = 0.0;
  try {
    FoxUnit unit("leg.f1", config);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'leg.f1'"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace dyson::runtime::fox
