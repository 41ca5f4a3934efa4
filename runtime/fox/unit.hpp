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
// the n_a weights addressed now are touched, held in n_a contiguous slots; the others' training
// is accumulated lazily and applied when they are addressed again.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/fox/cmac.hpp"
#include "runtime/fox/eligibility.hpp"
#include "runtime/fox/slots.hpp"
#include "runtime/fox/trace_table.hpp"
#include "runtime/learner.hpp"

namespace dyson::runtime::fox {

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
  FoxUnit(const FoxUnit&) = delete;  // the slots point into the unit's own storage
  FoxUnit& operator=(const FoxUnit&) = delete;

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
  // The whole FoxConfig in DND's words (docs/fox.md, "Checkpoints"): the number of inputs, each
  // input's range and resolution, n_a, weights, seed, displacements, the control period, the
  // eligibility profile and its time constant, alpha2, alpha1 (as used), beta, min, max,
  // gate_error, gate_edge, hold.
  std::vector<LearnerSetting> configuration() const override;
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
  // The weights addressed by the last sample (deduplicated, in the order of the association
  // units that first address them) and how many association units address each.
  std::span<const std::uint32_t> active_weights() const { return {active_.data(), list_active()}; }
  std::span<const int> active_multiplicity() const { return {multiplicity_.data(), list_active()}; }
  // The number of weights whose eligibility is still traced.
  std::size_t num_traced() const { return traces_.size(); }
  // Eligibility xi of a weight at the current step (O(1); zero when not traced).
  double eligibility(std::uint32_t weight) const;

  // A trace is dropped once its eligibility and first stage fall below this, relative to the
  // eligibility of a weight held active under an open gate (1).
  static constexpr double drop_threshold = FoxTraceTable::drop_threshold;

 private:
  using Trace = FoxTraceTable::Trace;

  // The step's helpers bind within the library (hidden): in a shared library, calls between
  // them would otherwise go through the PLT and could not be inlined.
  [[gnu::visibility("hidden")]] void address(const double* inputs);
  [[gnu::visibility("hidden")]] std::uint32_t rehash(int unit) const;
  [[gnu::visibility("hidden")]] void look_ahead(std::size_t input);
  [[gnu::visibility("hidden")]] void attach(int unit, std::uint32_t weight);
  [[gnu::visibility("hidden")]] void detach(int unit);
  [[gnu::visibility("hidden")]] void take(int unit, std::uint32_t weight);
  [[gnu::visibility("hidden")]] void release(int unit);
  [[gnu::visibility("hidden")]] void move_slot(int from, int to);
  [[gnu::visibility("hidden")]] void clear_slot(int unit);
  [[gnu::visibility("hidden")]] void sync_weights();
  [[gnu::visibility("hidden")]] void load_slots();
  [[gnu::visibility("hidden")]] double slot_sum() const;
  [[gnu::visibility("hidden")]] void rebase();
  [[gnu::visibility("hidden")]] void clear_traces();
  [[gnu::visibility("hidden")]] void add_trace(int unit);
  std::size_t list_active() const;

  std::string name_;
  FoxConfig config_;

  // Hot: what every step reads, together from a cache line's start (the configuration's numbers
  // copied in), so that the 18 units of the biped step out of L1 (docs/fox.md, "Speed").
  alignas(64) bool learning_ = true;
  // True when weights_ holds every addressed weight's current value (after weights()); the
  // slots then reload from it before the next step, so that weights written into the span count.
  bool weights_synced_ = true;
  bool sum_valid_ = false;  // slot_sum_ is the sum of the slots as they are
  bool quantised_valid_ = false;
  bool sampled_ = false;
  bool previous_gate_ = false;
  bool sample_and_hold_;
  bool gate_error_;   // FoxGating::error
  bool rising_edge_;  // FoxGateTrigger::rising_edge
  bool second_order_;
  int num_units_;               // n_a
  std::uint32_t num_inputs_;    // n_y
  int num_untraced_slots_ = 0;  // slots holding a weight without a trace
  int num_untraced_units_ = 0;  // in untraced_units_
  double output_ = 0.0;
  double raw_output_ = 0.0;
  double slot_sum_ = 0.0;  // sum of multiplicity * weight after the last learn()
  double output_min_, output_max_, dt_, alpha2_, beta_, alpha1_;
  // The addressed weights, one slot per association unit, structure of arrays (slot_storage_):
  // the lowest unit addressing a weight holds it (its value, eligibility and multiplicity, kept
  // eagerly); the others point to that unit and keep multiplicity 0, so that every step is a
  // loop over n_a contiguous slots (rounded up to an even number) and touches nothing else.
  Slots slots_;
  SlotFilter slot_filter_;                  // the slots' step's constant coefficients
  SlotKernel train_slots_ = slot_kernel();  // the slots' step, for this CPU
  // Per input, its quantum and a guess of the next quantum's change (in the direction the input
  // last moved): the unit whose cell would change and the weight it would address, hashed one
  // change ahead so that the memory of that weight and its trace is prefetched before it is
  // needed, and the hash is not repeated when the guess comes true. Four inputs a cache line.
  struct InputStep {
    int q = 0;
    int guess_unit = -1;  // -1: no guess (the edge of the range)
    std::uint32_t guess_weight = 0;
    std::int8_t direction = 1;   // +1 or -1, the sign of the last change
    bool trace_pending = false;  // the guess's trace is still to be looked up and prefetched
  };
  alignas(64) std::array<InputStep, CmacAddressing::max_inputs> inputs_;  // the first n_y in use
  // The traced weights (non-negligible eligibility) and their lazy training.
  FoxTraceTable traces_;
  CmacAddressing addressing_;

  // Touched when the addressed weights change, or less often.
  EligibilityFilter filter_;
  std::vector<double> weights_;
  std::vector<std::uint32_t> addressed_;  // the weight each unit addresses
  std::vector<int> owner_;                // the unit holding that weight's slot, -1: none yet
  std::size_t num_slots_;
  std::vector<double> slot_storage_;      // slots_' four arrays, one after the other
  std::vector<std::int32_t> slot_trace_;  // the held weight's position in traces_, or -1
  std::vector<int> cells_;                // p_ij of the current step, [i * n_y + j]
  std::vector<int> changed_;              // the units whose cell changed this step
  std::vector<int> untraced_units_;       // units that took an untraced weight since the last drive
  std::vector<std::uint8_t> is_changed_;
  std::vector<int> lookahead_cells_;           // [j * n_y + j']: the guessed unit's cells
  mutable std::vector<std::uint32_t> active_;  // active_weights(), filled on demand
  mutable std::vector<int> multiplicity_;
};

// For generated code: builds a unit, reporting a bad configuration (a DND setting or a --set
// value) as a RunError naming the unit, the user's mistake, not an internal error.
std::unique_ptr<FoxUnit> make_fox_unit(std::string name, FoxConfig config);

}  // namespace dyson::runtime::fox
