// The traced weights of a FOX unit (docs/fox.md, "Implementation"): a compact table of traces,
// one for each weight whose eligibility is not yet negligible, found through an open-addressed
// index (weight -> trace, at most half full), and the lazy training of the traced weights that are
// not addressed now. Such a weight decays freely, xi_m = c^(m-s) (xi_s + (m-s) h s_s), so its
// training over the steps it missed follows from two running sums of the training signal r,
// P = sum r_m c^(m-B) and Q = sum r_m (m-B) c^(m-B) since a base step B, applied when the weight is
// addressed again (catch_up). The base is moved every rebase period (rebase).
//
// FoxUnit calls the functions defined here once or a few times per step: they stay inline.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "runtime/fox/cmac.hpp"
#include "runtime/fox/eligibility.hpp"

namespace dyson::runtime::fox {

class FoxTraceTable {
 public:
  // A traced weight's eligibility and lazy-training bookkeeping (docs/fox.md, "Implementation"):
  // `step` is the step its state is valid at, `p`/`q` the accumulators' values then. While the
  // weight is addressed (owner >= 0) its state lives in that association unit's slot instead.
  struct Trace {
    EligibilityState state;
    double p = 0.0;
    double q = 0.0;
    double inverse = 1.0;  // c^-(step - B)
    std::int64_t step = 0;
    std::uint32_t weight = 0;
    std::int32_t owner = -1;  // the association unit whose slot holds the weight, or -1
  };

  // The state of the addressed weights, in FoxUnit's slots: a trace with owner i keeps its
  // eligibility in xi[i] and stage[i], and trace[i] is its position in the table (or -1).
  struct SlotStates {
    double* xi;
    double* stage;
    std::int32_t* trace;
  };

  // A trace is dropped once its eligibility and first stage fall below this, relative to the
  // eligibility of a weight held active under an open gate (1).
  static constexpr double drop_threshold = 1e-6;

  // Reserves room for a trace of each of `num_weights` weights, so that no step allocates.
  FoxTraceTable(const EligibilityFilter& filter, double dt, std::size_t num_weights);

  std::size_t size() const { return traces_.size(); }
  Trace& operator[](std::int32_t t) { return traces_[static_cast<std::size_t>(t)]; }
  const Trace& operator[](std::int32_t t) const { return traces_[static_cast<std::size_t>(t)]; }

  // The position of a weight's trace, or -1 when it has none.
  std::int32_t find(std::uint32_t weight) const {
    const std::size_t mask = index_.size() - 1;
    for (std::size_t b = bucket(weight);; b = (b + 1) & mask) {
      const Bucket& entry = index_[b];
      if (entry.trace < 0) return -1;
      if (entry.weight == weight) return entry.trace;
    }
  }
  // A hint that find(weight) is about to be called: its index bucket is fetched.
  void prefetch_bucket(std::uint32_t weight) const { __builtin_prefetch(&index_[bucket(weight)]); }

  // A new trace for `weight`, held in the slot of association unit `owner`; returns its position.
  std::int32_t add(std::uint32_t weight, std::int32_t owner) {
    // Within the capacity reserved at construction: at most n_w traces, 2 n_w buckets.
    if (2 * (traces_.size() + 1) > index_.size()) {
      index_traces(2 * index_.size());
    }
    const auto t = static_cast<std::int32_t>(traces_.size());
    Trace trace;
    trace.weight = weight;
    trace.owner = owner;
    traces_.push_back(trace);
    const std::size_t mask = index_.size() - 1;
    std::size_t b = bucket(trace.weight);
    while (index_[b].trace >= 0) b = (b + 1) & mask;
    index_[b] = {trace.weight, t};
    return t;
  }

  // Applies the training a trace not held in a slot missed since its step to its weight (in
  // `weights`, the unit's table) and brings its state to the current step.
  void catch_up(Trace& t, double* weights) const {
    if (t.step == step_) return;
    // Steps t.step .. step_-1 passed without this weight being addressed: its eligibility decayed
    // freely, xi_m = c^(m-s) (xi_s + (m-s) h stage_s), and it was trained with sum r_m xi_m dt.
    const std::int64_t n = step_ - t.step;
    const std::int64_t offset = t.step - base_;
    const double dp = p_ - t.p;
    const double dq = q_ - t.q;
    // c^-(s-B) was kept with the trace and c^(k-B) is the table's current entry: the table is not
    // read at the trace's scattered steps.
    const double inverse = t.inverse;
    const double s0 = dp * inverse;                                       // sum r_m c^(m-s)
    const double s1 = (dq - static_cast<double>(offset) * dp) * inverse;  // sum r_m (m-s) c^(m-s)
    weights[t.weight] += dt_ * (t.state.xi * s0 + filter_.h() * t.state.stage * s1);
    filter_.decay(t.state, n, powers_[step_ - base_].c_n * inverse);  // c^n = c^(k-B) c^-(s-B)
    t.step = step_;
    t.p = p_;
    t.q = q_;
    t.inverse = powers_[step_ - base_].inverse;
  }

  // A weight is no longer addressed: its eligibility goes back to its trace, valid at this step
  // with the accumulators' values now.
  void release(std::int32_t t, EligibilityState state) {
    Trace& trace = (*this)[t];
    trace.state = state;
    trace.step = step_;
    trace.p = p_;
    trace.q = q_;
    trace.inverse = powers_[step_ - base_].inverse;
    trace.owner = -1;
  }

  // The end of a step with training signal r: the accumulators after this step, from which every
  // traced weight not addressed now gets r's share lazily (catch_up). True when the base is due
  // to move: call rebase() then.
  bool end_step(double r) {
    const std::int64_t offset = step_ - base_;
    // Read in order, a line in 8 steps.
    __builtin_prefetch(&powers_[std::min(offset + 8, rebase_period_)]);
    const double c_n = powers_[offset].c_n;
    p_ += r * c_n;
    q_ += r * static_cast<double>(offset) * c_n;
    ++step_;
    return step_ - base_ >= rebase_period_;
  }

  // Not per step (a rebase comes every rebase period; the others at an iteration's start or on
  // request), so these are out of line.
  // Brings every trace to this step, drops the negligible ones, and restarts the accumulators.
  // Returns how many slots hold a weight whose trace was dropped (their state is cleared).
  int rebase(double* weights, const SlotStates& slots);
  // Applies the pending training of every trace not held in a slot (catch_up).
  void catch_up_all(double* weights);
  // Drops every trace and restarts at step 0.
  void clear();
  // A trace's state at the current step, without its training (inspection).
  EligibilityState decayed(const Trace& t) const {
    EligibilityState state = t.state;
    filter_.decay(state, step_ - t.step, powers_[step_ - t.step].c_n);
    return state;
  }

 private:
  // A bucket of the open-addressed index from a weight to its trace (trace < 0: empty).
  struct Bucket {
    std::uint32_t weight;
    std::int32_t trace;
  };
  std::size_t bucket(std::uint32_t weight) const { return (weight * golden_gamma) >> index_shift_; }
  void index_traces(std::size_t num_buckets);  // also when add() needs more buckets
  double c_pow(std::int64_t n) const { return std::exp(-static_cast<double>(n) * filter_.h()); }

  // Lazy training: at step k, P = sum_{m<k} r_m c^(m-B), Q = sum_{m<k} r_m (m-B) c^(m-B) over
  // the training signals r_m since the base step B; rebased every rebase_period_ steps. First,
  // in one cache line, as what every step reads (end_step).
  alignas(64) std::int64_t step_ = 0;
  std::int64_t base_ = 0;
  std::int64_t rebase_period_ = 1;
  double p_ = 0.0;
  double q_ = 0.0;
  // c^n and c^-n, n = 0..rebase_period_, read at n = k - B, together: one stream of lines.
  struct Power {
    double c_n;
    double inverse;
  };
  std::vector<Power> powers_;

  // The traced weights (non-negligible eligibility), compact: O(traced) memory in use, not
  // O(n_w), and an open-addressed index from weight to trace (a power of two of buckets, at
  // most half full). Capacity for n_w traces is reserved at construction.
  std::vector<Bucket> index_;
  int index_shift_ = 0;  // 64 - log2(index_.size())
  std::vector<Trace> traces_;
  std::size_t min_buckets_ = 0;

  EligibilityFilter filter_;  // the unit's
  double dt_;
};

}  // namespace dyson::runtime::fox
