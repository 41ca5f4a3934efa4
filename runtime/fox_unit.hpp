// A FOX learning unit (thesis chapter 7; docs/fox.md): a CMAC whose weights each carry an
// eligibility, so that an error seen now trains the weights that were active earlier, as the
// eligibility profile says the controlled system responds. Generated code builds one per DND FOX
// block and calls, once per control step of dt and in this order:
//
//   u = unit.output(inputs, sample);   // the CMAC recall at the inputs (limited, held)
//   ... the rest of the step computes the error e and the gate g from the signals ...
//   unit.learn(e, g);                  // train with e, then advance the eligibilities by dt
//
// Neither call allocates, and a step's cost does not depend on n_w (nor on t_max / dt): only
// the n_a weights addressed now are touched; the others' training is accumulated lazily.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/fox_cmac.hpp"
#include "runtime/fox_eligibility.hpp"
#include "runtime/learner.hpp"

namespace dyson::runtime {

// What the gate multiplies (thesis section 7.6): the eligibility driving force (the default), or
// the error.
enum class FoxGating : std::uint8_t { eligibility, error };

// How the gate signal acts: while it is true (level), or as a unit impulse at the step where it
// becomes true (rising_edge: the thesis' "edge triggered" gate of section 7.5.3).
enum class FoxGateTrigger : std::uint8_t { level, rising_edge };

// Everything table 7.5 gives a unit, with its defaults. Fixed once the unit is built.
struct FoxConfig {
  std::vector<FoxInput> inputs;      // per input: min, max, resolution (80..200 in table 7.5)
  int num_association_units = 20;    // n_a
  std::size_t num_weights = 100000;  // n_w
  double dt = 0.001;                 // the control period at which output/learn are called, s
  EligibilityProfile profile = EligibilityProfile::second_order;
  double time_constant = 0.5;    // t_max (second order; the peak time) or tau (first order)
  double alpha2 = 0.0;           // eligibility learning rate
  double beta = 0.0;             // output limiting factor
  std::optional<double> alpha1;  // overshoot learning rate; unset: 0.01 alpha2 (table 7.5)
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  FoxGating gating = FoxGating::eligibility;
  FoxGateTrigger gate_trigger = FoxGateTrigger::level;
  bool sample_and_hold = false;                 // output() holds its value until `sample` is true
  std::uint64_t seed = 1;                       // displacement permutations and hash
  std::vector<std::vector<int>> displacements;  // optional: d_ij per input j (tests)
};

class FoxUnit final : public Learner {
 public:
  // Throws std::invalid_argument on a bad configuration, naming the unit.
  FoxUnit(std::string name, FoxConfig config);

  // Step k, first call. The CMAC recall x = sum of the addressed weights at `inputs` (one value
  // per configured input), clamped to [output_min, output_max]. With sample_and_hold, the value
  // and the addressed weights are taken only when `sample` is true (and at the first call of an
  // iteration) and held otherwise; without it `sample` is ignored. Returns x.
  double output(const double* inputs, bool sample = true);

  // Step k, second call, after output(): trains the weights with the error e of this step (a
  // positive error raises the output), then advances every eligibility by dt with this step's
  // activity times the gate. Does nothing while learning is off.
  void learn(double error, bool gate);

  // Learner.
  const char* name() const override { return name_.c_str(); }
  // Brings the lazily accumulated training up to date first (O(traced weights), not per step).
  std::span<double> weights() override;
  // Applies pending training, then clears eligibilities, the held output and the gate's edge
  // state; the weights stay. Call it after loading weights, before the first step.
  void begin_iteration() override;
  // Off: learn() does nothing (recall only). Either way the eligibilities start again from zero.
  void set_learning(bool enabled) override;

  // Inspection, for tests and traces.
  const FoxConfig& config() const { return config_; }
  const CmacAddressing& addressing() const { return addressing_; }
  bool learning() const { return learning_; }
  double unlimited_output() const { return raw_output_; }  // the sum before clamping
  double alpha1() const { return alpha1_; }
  // The weights addressed by the last sample (deduplicated) and how many association units
  // address each.
  std::span<const std::uint32_t> active_weights() const { return {active_.data(), num_active_}; }
  std::span<const int> active_multiplicity() const { return {multiplicity_.data(), num_active_}; }
  // The number of weights whose eligibility is still traced.
  std::size_t num_traced() const { return traced_.size(); }
  // Eligibility xi of a weight at the current step (O(1); zero when not traced).
  double eligibility(std::uint32_t weight) const;

  // A trace is dropped once its eligibility and first stage fall below this, relative to the
  // eligibility of a weight held active under an open gate (1).
  static constexpr double drop_threshold = 1e-6;

 private:
  // A weight's eligibility and the lazy-training bookkeeping (docs/fox.md, "Implementation"):
  // `step` is the step its state is valid at, `p`/`q` the accumulators' values then.
  struct Trace {
    EligibilityState state;
    double p = 0.0;
    double q = 0.0;
    std::int64_t step = 0;
    std::int32_t slot = -1;  // position in traced_, or -1 when not traced
  };

  void address(const double* inputs);
  void catch_up(std::uint32_t weight);
  void catch_up_all();
  void rebase();
  void clear_traces();

  std::string name_;
  FoxConfig config_;
  CmacAddressing addressing_;
  EligibilityFilter filter_;
  double alpha1_;
  bool learning_ = true;

  std::vector<double> weights_;
  std::vector<Trace> traces_;          // per weight
  std::vector<std::uint32_t> traced_;  // weights with a live trace

  // Lazy training: at step k, P = sum_{m<k} r_m c^(m-B), Q = sum_{m<k} r_m (m-B) c^(m-B) over
  // the training signals r_m since the base step B; rebased every rebase_period_ steps.
  std::int64_t step_ = 0;
  std::int64_t base_ = 0;
  std::int64_t rebase_period_ = 1;
  double p_ = 0.0;
  double q_ = 0.0;
  std::vector<double> c_pow_;      // c^n, n = 0..rebase_period_
  std::vector<double> c_pow_inv_;  // c^-n

  // The current step's addressing and output.
  std::vector<int> quantised_;
  bool quantised_valid_ = false;
  std::vector<int> cells_;                // p_ij of the current step, [i * n_y + j]
  std::vector<std::uint8_t> dirty_;       // per association unit: its cell changed this step
  std::vector<std::uint32_t> addressed_;  // n_a, one per association unit
  std::vector<std::int32_t> buckets_;     // deduplication: open addressing, a power of two >= 2 n_a
  int bucket_shift_ = 0;                  // 64 - log2(buckets_.size())
  std::vector<std::uint32_t> active_;     // deduplicated: the first num_active_ entries
  std::vector<int> multiplicity_;         // how many association units address each
  std::size_t num_active_ = 0;
  bool sampled_ = false;
  bool previous_gate_ = false;
  double output_ = 0.0;
  double raw_output_ = 0.0;
};

// For generated code: builds a unit, reporting a bad configuration (a DND setting or a --set
// value) as a RunError naming the unit, the user's mistake, not an internal error.
std::unique_ptr<FoxUnit> make_fox_unit(std::string name, FoxConfig config);

}  // namespace dyson::runtime
