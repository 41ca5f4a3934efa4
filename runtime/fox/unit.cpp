#include "runtime/fox/unit.hpp"

#include "runtime/fox/slot_loop.hpp"
#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace dyson::runtime::fox {
namespace {

// Slots for n_a association units: an even number, for the two-lane sums (the last one, when
// n_a is odd, never holds a weight).
std::size_t num_slots(int num_association_units) {
  return static_cast<std::size_t>(num_association_units + 1) / 2 * 2;
}

// A hint that the line at p is about to be used (GCC and Clang).
inline void prefetch(const void* p) {
  __builtin_prefetch(p);
}

void check(bool ok, const std::string& unit, const std::string& message) {
  if (!ok) throw std::invalid_argument("FOX unit '" + unit + "': " + message);
}

CmacAddressing make_addressing(const std::string& name, const FoxConfig& config) {
  try {
    return CmacAddressing(config.inputs, config.num_association_units, config.num_weights,
                          config.seed, config.displacements);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("FOX unit '" + name + "': " + error.what());
  }
}

FoxConfig checked(const std::string& name, FoxConfig config) {
  check(std::isfinite(config.dt) && config.dt > 0.0, name, "dt must be positive");
  check(std::isfinite(config.time_constant) && config.time_constant > 0.0, name,
        "the eligibility time constant (t_max) must be positive");
  check(std::isfinite(config.alpha2) && config.alpha2 >= 0.0, name, "alpha2 must be >= 0");
  check(std::isfinite(config.beta) && config.beta >= 0.0, name, "beta must be >= 0");
  check(!config.alpha1 || (std::isfinite(*config.alpha1) && *config.alpha1 >= 0.0), name,
        "alpha1 must be >= 0");
  check(!std::isnan(config.output_min) && !std::isnan(config.output_max) &&
            config.output_min <= config.output_max,
        name, "output_min must not exceed output_max");
  return config;
}

}  // namespace

FoxUnit::FoxUnit(std::string name, FoxConfig config)
    : name_(std::move(name)),
      config_(checked(name_, std::move(config))),
      sample_and_hold_(config_.sample_and_hold),
      gate_error_(config_.gating == FoxGating::error),
      rising_edge_(config_.gate_trigger == FoxGateTrigger::rising_edge),
      second_order_(config_.profile == EligibilityProfile::second_order),
      num_units_(config_.num_association_units),
      num_inputs_(static_cast<std::uint32_t>(config_.inputs.size())),
      output_min_(config_.output_min),
      output_max_(config_.output_max),
      dt_(config_.dt),
      alpha2_(config_.alpha2),
      beta_(config_.beta),
      alpha1_(config_.alpha1.value_or(0.01 * config_.alpha2)),
      traces_(EligibilityFilter(config_.profile, config_.time_constant, config_.dt), config_.dt,
              config_.num_weights),
      addressing_(make_addressing(name_, config_)),
      filter_(config_.profile, config_.time_constant, config_.dt),
      weights_(config_.num_weights, 0.0),
      addressed_(config_.num_association_units, 0),
      owner_(config_.num_association_units, -1),
      num_slots_(num_slots(config_.num_association_units)),
      slot_storage_(4 * num_slots_, 0.0),
      slot_trace_(num_slots_, -1),
      cells_(config_.inputs.size() * config_.num_association_units, 0),
      changed_(config_.num_association_units),
      untraced_units_(config_.num_association_units),
      is_changed_(config_.num_association_units, 0),
      lookahead_cells_(config_.inputs.size() * config_.inputs.size(), 0),
      active_(config_.num_association_units),
      multiplicity_(config_.num_association_units) {
  double* storage = slot_storage_.data();
  slots_ = {storage, storage + num_slots_, storage + 2 * num_slots_, storage + 3 * num_slots_,
            num_slots_};
  slot_filter_ = {dt_, filter_.c(), filter_.h() * filter_.c(), filter_.drive_gain_xi(),
                  1.0 - filter_.c()};
}

std::vector<LearnerSetting> FoxUnit::configuration() const {
  using output::format_double;
  const auto yes_no = [](bool value) { return std::string(value ? "true" : "false"); };
  std::vector<LearnerSetting> settings;
  settings.push_back({"the number of inputs", std::to_string(config_.inputs.size())});
  for (std::size_t j = 0; j < config_.inputs.size(); ++j) {
    const FoxInput& input = config_.inputs[j];
    settings.push_back({"input " + std::to_string(j + 1), "in [" + format_double(input.min) + ", " +
                                                              format_double(input.max) + "] / " +
                                                              std::to_string(input.resolution)});
  }
  settings.push_back({"n_a", std::to_string(config_.num_association_units)});
  settings.push_back({"weights", std::to_string(config_.num_weights)});
  settings.push_back({"seed", std::to_string(config_.seed)});
  // Given displacements (tests) are recorded by a digest: the permutations themselves can be
  // thousands of numbers. FNV-1a over the numbers, as checkpoints' checksum.
  std::string displacements = "drawn from the seed";
  if (!config_.displacements.empty()) {
    std::uint64_t hash = 14695981039346656037ULL;
    for (const std::vector<int>& input : config_.displacements) {
      for (const int d : input) {
        for (int byte = 0; byte < 4; ++byte) {
          hash ^= static_cast<std::uint32_t>(d) >> (8 * byte) & 0xffu;
          hash *= 1099511628211ULL;
        }
      }
      hash ^= 0xffu;  // the end of an input's permutation
      hash *= 1099511628211ULL;
    }
    displacements = "given (digest " + std::to_string(hash) + ")";
  }
  settings.push_back({"displacements", displacements});
  settings.push_back({"the control period", format_double(config_.dt) + " s", true});
  const bool second = config_.profile == EligibilityProfile::second_order;
  settings.push_back(
      {"the eligibility", second ? "second order (t_max)" : "first order (tau)", true});
  settings.push_back({second ? "t_max" : "tau", format_double(config_.time_constant) + " s", true});
  settings.push_back({"alpha2", format_double(config_.alpha2), true});
  settings.push_back({"alpha1", format_double(alpha1_), true});
  settings.push_back({"beta", format_double(config_.beta), true});
  settings.push_back({"min", format_double(config_.output_min)});
  settings.push_back({"max", format_double(config_.output_max)});
  settings.push_back({"gate_error", yes_no(config_.gating == FoxGating::error), true});
  settings.push_back(
      {"gate_edge", yes_no(config_.gate_trigger == FoxGateTrigger::rising_edge), true});
  settings.push_back({"hold", yes_no(config_.sample_and_hold), true});
  return settings;
}

void FoxUnit::address(const double* inputs) {
  const std::size_t ny = num_inputs_;
  const int na = num_units_;
  if (!quantised_valid_) {  // the first call of an iteration: every unit, from scratch
    quantised_valid_ = true;
    int quantised[CmacAddressing::max_inputs];
    for (std::size_t j = 0; j < ny; ++j)
      quantised[j] = inputs_[j].q = addressing_.quantise(j, inputs[j]);
    for (int i = 0; i < na; ++i)
      if (owner_[i] >= 0) detach(i);
    for (int i = 0; i < na; ++i) {
      int* cell = &cells_[static_cast<std::size_t>(i) * ny];
      addressing_.cell(i, quantised, cell);
      attach(i, addressing_.weight_index(i, cell));
    }
    for (std::size_t j = 0; j < ny; ++j) look_ahead(j);
    sum_valid_ = false;
    return;
  }
  // The guesses made at earlier steps: their index buckets have arrived, so their traces can be
  // found and prefetched in turn.
  for (std::size_t j = 0; j < ny; ++j) {
    InputStep& input = inputs_[j];
    if (!input.trace_pending) continue;
    input.trace_pending = false;
    const std::int32_t t = traces_.find(input.guess_weight);
    if (t >= 0) prefetch(&traces_[t]);
  }
  // Only the association units whose cell p_ij changed are re-hashed. With d_ij a permutation
  // of 0..n_a-1, p_ij = floor((q_j + d_ij) / n_a) changes between q and q' exactly for the units
  // whose q_j + d_ij crosses a multiple of n_a: one unit per quantum, found by the inverse
  // permutation (docs/fox.md, "Implementation").
  std::size_t num_changed = 0;
  auto mark = [&](int i) {
    if (!is_changed_[i]) is_changed_[i] = 1, changed_[num_changed++] = i;
  };
  std::uint32_t moved_inputs = 0;  // bit j: q_j changed
  for (std::size_t j = 0; j < ny; ++j) {
    const int q = addressing_.quantise(j, inputs[j]);
    InputStep& input = inputs_[j];
    const int previous = input.q;
    if (q == previous) continue;
    input.q = q;
    moved_inputs |= 1u << j;
    input.direction = static_cast<std::int8_t>(q > previous ? 1 : -1);
    const int lo = std::min(q, previous), hi = std::max(q, previous);
    if (hi - lo >= na) {
      for (int i = 0; i < na; ++i) {
        int& cell = cells_[static_cast<std::size_t>(i) * ny + j];
        const int p = (q + addressing_.displacement(i, j)) / na;
        if (p != cell) cell = p, mark(i);
      }
      continue;
    }
    for (int v = lo + 1; v <= hi; ++v) {  // v + d = 0 (mod n_a): the unit with d crosses
      const int d = (na - v % na) % na;
      const int i = addressing_.unit_with_displacement(j, d);
      cells_[static_cast<std::size_t>(i) * ny + j] = (q + d) / na;
      mark(i);
    }
  }
  if (moved_inputs == 0) return;
  for (std::size_t k = 0; k < num_changed; ++k) {
    const int i = changed_[k];
    const std::uint32_t w = rehash(i);
    if (w == addressed_[i]) continue;
    detach(i);
    attach(i, w);
    sum_valid_ = false;
  }
  // New guesses for the inputs that moved, and for those whose guessed unit moved.
  for (std::size_t j = 0; j < ny; ++j) {
    const int guessed = inputs_[j].guess_unit;
    if ((moved_inputs >> j & 1u) || (guessed >= 0 && is_changed_[guessed])) look_ahead(j);
  }
  for (std::size_t k = 0; k < num_changed; ++k) is_changed_[changed_[k]] = 0;
}

std::uint32_t FoxUnit::rehash(int unit) const {
  // The weight of the unit's new cell: the guess's, when a guess foresaw exactly this cell.
  const std::size_t ny = num_inputs_;
  const int* cell = &cells_[static_cast<std::size_t>(unit) * ny];
  for (std::size_t j = 0; j < ny; ++j) {
    if (inputs_[j].guess_unit != unit) continue;
    const int* guessed = &lookahead_cells_[j * ny];
    bool same = true;
    for (std::size_t jj = 0; jj < ny; ++jj) same &= cell[jj] == guessed[jj];
    if (same) return inputs_[j].guess_weight;
  }
  return addressing_.weight_index(unit, cell);
}

void FoxUnit::look_ahead(std::size_t j) {
  // The next quantum of input j in its last direction, q -> q + s, moves the one unit whose
  // q + s + d_ij (s = 1) or q + d_ij (s = -1) is a multiple of n_a.
  const std::size_t ny = num_inputs_;
  const int na = num_units_;
  InputStep& input = inputs_[j];
  const int q = input.q, next = q + input.direction;
  if (next < 0 || next >= addressing_.resolution(j)) {
    input.guess_unit = -1;
    return;
  }
  const int v = std::max(q, next);
  const int d = (na - v % na) % na;
  const int i = addressing_.unit_with_displacement(j, d);
  int* cell = &lookahead_cells_[j * ny];
  std::copy_n(&cells_[static_cast<std::size_t>(i) * ny], ny, cell);
  cell[j] = (next + d) / na;
  input.guess_unit = i;
  input.guess_weight = addressing_.weight_index(i, cell);
  input.trace_pending = true;
  // What the change will touch: the weight it addresses and its index bucket (its trace next
  // step, once the bucket is in), and the weight and trace it leaves.
  prefetch(&weights_[input.guess_weight]);
  traces_.prefetch_bucket(input.guess_weight);
  if (owner_[i] == i) {
    prefetch(&weights_[addressed_[i]]);
    if (slot_trace_[i] >= 0) prefetch(&traces_[slot_trace_[i]]);
  }
}

void FoxUnit::attach(int unit, std::uint32_t weight) {
  // Two association units may hash to one weight: it is then active with multiplicity 2, held
  // by the lower unit's slot.
  const int na = num_units_;
  int matches = 0;  // a quick count first (no early exit, vectorised): collisions are rare
  for (int j = 0; j < na; ++j) matches += addressed_[j] == weight ? 1 : 0;
  addressed_[unit] = weight;
  int holder = -1;
  for (int j = 0; matches > 0 && j < na && holder < 0; ++j)
    if (j != unit && owner_[j] >= 0 && addressed_[j] == weight) holder = owner_[j];
  if (holder < 0) {
    take(unit, weight);
    return;
  }
  if (holder < unit) {
    owner_[unit] = holder;
    slots_.multiplicity[holder] += 1.0;
    return;
  }
  move_slot(holder, unit);
  slots_.multiplicity[unit] += 1.0;
  for (int j = 0; j < na; ++j)
    if (owner_[j] == holder) owner_[j] = unit;
  owner_[unit] = unit;
}

void FoxUnit::detach(int unit) {
  const int holder = owner_[unit];
  owner_[unit] = -1;
  if (holder != unit) {
    slots_.multiplicity[holder] -= 1.0;
    return;
  }
  // The unit held the weight: the next unit addressing it takes the slot over, if any.
  const int na = num_units_;
  int next = -1;
  for (int j = unit + 1; j < na; ++j) {
    if (owner_[j] != unit) continue;
    if (next < 0) {
      next = j;
      move_slot(unit, next);
      slots_.multiplicity[next] -= 1.0;
    }
    owner_[j] = next;
  }
  if (next < 0) release(unit);
}

void FoxUnit::take(int unit, std::uint32_t weight) {
  // A weight becomes addressed: its trace, if it has one, catches up with the training it missed.
  const std::int32_t t = traces_.find(weight);
  if (t >= 0) {
    Trace& trace = traces_[t];
    traces_.catch_up(trace, weights_.data());
    trace.owner = unit;
    slots_.xi[unit] = trace.state.xi;
    slots_.stage[unit] = trace.state.stage;
  } else {
    slots_.xi[unit] = 0.0;
    slots_.stage[unit] = 0.0;
    ++num_untraced_slots_;
    if (num_untraced_units_ < num_units_) untraced_units_[num_untraced_units_++] = unit;
  }
  slot_trace_[unit] = t;
  slots_.weight[unit] = weights_[weight];
  slots_.multiplicity[unit] = 1.0;
  owner_[unit] = unit;
}

void FoxUnit::release(int unit) {
  // A weight is no longer addressed: its value goes back to the table, its eligibility to its
  // trace, valid at this step with the accumulators' values now.
  weights_[addressed_[unit]] = slots_.weight[unit];
  const std::int32_t t = slot_trace_[unit];
  if (t >= 0) {
    traces_.release(t, {slots_.stage[unit], slots_.xi[unit]});
  } else {
    --num_untraced_slots_;
  }
  clear_slot(unit);
}

void FoxUnit::move_slot(int from, int to) {
  slots_.weight[to] = slots_.weight[from];
  slots_.xi[to] = slots_.xi[from];
  slots_.stage[to] = slots_.stage[from];
  slots_.multiplicity[to] = slots_.multiplicity[from];
  slot_trace_[to] = slot_trace_[from];
  if (slot_trace_[to] >= 0) traces_[slot_trace_[to]].owner = to;
  clear_slot(from);
}

void FoxUnit::clear_slot(int unit) {
  slots_.weight[unit] = 0.0;
  slots_.xi[unit] = 0.0;
  slots_.stage[unit] = 0.0;
  slots_.multiplicity[unit] = 0.0;
  slot_trace_[unit] = -1;
}

double FoxUnit::output(const double* inputs, bool sample) {
  if (sample_and_hold_ && sampled_ && !sample) return output_;
  if (weights_synced_) load_slots();
  address(inputs);
  // The sum of the addressed weights, each counted with its multiplicity: learn() computed it
  // already, unless a slot changed since.
  const double x = sum_valid_ ? slot_sum_ : slot_sum();
  raw_output_ = x;
  output_ = std::clamp(x, output_min_, output_max_);
  sampled_ = true;
  return output_;
}

void FoxUnit::learn(double error, bool gate) {
  if (!learning_) return;
  if (weights_synced_) load_slots();
  // The gate g(t): 1 while true, or a unit impulse (1/dt for one step) at a rising edge.
  double g = 0.0;
  if (!rising_edge_)
    g = gate ? 1.0 : 0.0;
  else
    g = gate && !previous_gate_ ? 1.0 / dt_ : 0.0;
  previous_gate_ = gate;
  const double drive = gate_error_ ? 1.0 : g;
  // The training signal r = gamma (alpha2 e - beta x): learning plus output limiting.
  const double r = (gate_error_ ? g : 1.0) * (alpha2_ * error - beta_ * output_);
  const double overshoot = raw_output_ - output_;  // nonzero only while the output is clamped

  // The addressed weights, in their slots: trained with xi at t_k, then their eligibilities
  // advanced with this step's drive, and the next output's sum taken on the way (output()
  // reuses it unless a slot changes in between).
  const double shrink = alpha1_ * overshoot;
  slot_sum_ = train_slots_(slots_, slot_filter_, shrink, dt_ * r, drive,
                           {shrink != 0.0, drive != 0.0, second_order_});
  sum_valid_ = true;
  // A weight driven for the first time since its trace was dropped is traced from now on: those
  // taken since the last drive, and, should a slot have moved meanwhile, a search for the rest.
  if (num_untraced_slots_ > 0 && drive != 0.0) {
    for (int k = 0; k < num_untraced_units_; ++k) {
      const int i = untraced_units_[k];
      if (owner_[i] == i && slot_trace_[i] < 0) add_trace(i);
    }
    for (int i = 0; num_untraced_slots_ > 0 && i < num_units_; ++i)
      if (owner_[i] == i && slot_trace_[i] < 0) add_trace(i);
  }
  if (drive != 0.0) num_untraced_units_ = 0;

  // The accumulators after this step: every traced weight not addressed now gets r's share
  // lazily from them (catch_up).
  if (traces_.end_step(r)) rebase();
}

void FoxUnit::sync_weights() {
  if (weights_synced_) return;
  for (int i = 0; i < static_cast<int>(owner_.size()); ++i)
    if (owner_[i] == i) weights_[addressed_[i]] = slots_.weight[i];
  traces_.catch_up_all(weights_.data());
  weights_synced_ = true;
}

void FoxUnit::load_slots() {
  for (int i = 0; i < static_cast<int>(owner_.size()); ++i)
    if (owner_[i] == i) slots_.weight[i] = weights_[addressed_[i]];
  weights_synced_ = false;
  sum_valid_ = false;
}

double FoxUnit::slot_sum() const {
  return sum_slots(slots_);
}

void FoxUnit::rebase() {
  // Every trace brought to this step, the negligible ones dropped, also from the slots.
  num_untraced_slots_ +=
      traces_.rebase(weights_.data(), {slots_.xi, slots_.stage, slot_trace_.data()});
}

void FoxUnit::clear_traces() {
  traces_.clear();
  num_untraced_slots_ = 0;
  for (int i = 0; i < static_cast<int>(owner_.size()); ++i) {
    slots_.xi[i] = 0.0;
    slots_.stage[i] = 0.0;
    slot_trace_[i] = -1;
    if (owner_[i] == i) ++num_untraced_slots_;
  }
}

void FoxUnit::add_trace(int unit) {
  slot_trace_[unit] = traces_.add(addressed_[unit], unit);
  --num_untraced_slots_;
}

std::size_t FoxUnit::list_active() const {
  std::size_t n = 0;
  for (int i = 0; i < static_cast<int>(owner_.size()); ++i) {
    if (owner_[i] != i) continue;
    active_[n] = addressed_[i];
    multiplicity_[n++] = static_cast<int>(slots_.multiplicity[i]);
  }
  return n;
}

double FoxUnit::eligibility(std::uint32_t weight) const {
  if (weight >= weights_.size()) throw std::out_of_range("FOX: weight index out of range");
  const std::int32_t t = traces_.find(weight);
  if (t < 0) return 0.0;
  const Trace& trace = traces_[t];
  if (trace.owner >= 0) return slots_.xi[trace.owner];
  return traces_.decayed(trace).xi;
}

std::span<double> FoxUnit::weights() {
  sync_weights();
  return weights_;
}

void FoxUnit::begin_iteration() {
  sync_weights();  // errors already seen still train the weights they were eligible for
  clear_traces();
  for (int i = 0; i < static_cast<int>(owner_.size()); ++i) {
    owner_[i] = -1;
    clear_slot(i);
  }
  num_untraced_slots_ = 0;
  sum_valid_ = false;
  sampled_ = false;
  previous_gate_ = false;
  quantised_valid_ = false;
  output_ = 0.0;
  raw_output_ = 0.0;
}

void FoxUnit::set_learning(bool enabled) {
  sync_weights();
  clear_traces();
  learning_ = enabled;
}

std::unique_ptr<FoxUnit> make_fox_unit(std::string name, FoxConfig config) {
  if (!(config.dt > 0.0)) {
    throw std::logic_error("FOX unit '" + name + "' built before the control period was set");
  }
  try {
    return std::make_unique<FoxUnit>(std::move(name), std::move(config));
  } catch (const std::invalid_argument& e) {
    throw RunError(e.what());
  }
}

}  // namespace dyson::runtime::fox
