#include "runtime/fox/trace_table.hpp"

namespace dyson::runtime::fox {
namespace {

// Rebase the lazy accumulators before c^(k-B) falls below this: their differences then lose at
// most 4 of double's 16 digits.
constexpr double rebase_decay = 1e-4;
constexpr std::int64_t max_rebase_period = 4096;

}  // namespace

FoxTraceTable::FoxTraceTable(const EligibilityFilter& filter, double dt, std::size_t num_weights)
    : filter_(filter), dt_(dt) {
  // Room for every weight's trace, so that no step allocates; only the traces in use are touched.
  traces_.reserve(num_weights);
  std::size_t max_buckets = 16;
  while (max_buckets < 2 * num_weights) max_buckets *= 2;
  index_.reserve(max_buckets);
  min_buckets_ = std::min<std::size_t>(max_buckets, 1024);
  index_traces(min_buckets_);
  rebase_period_ = std::clamp<std::int64_t>(
      static_cast<std::int64_t>(std::log(1.0 / rebase_decay) / filter_.h()), 1, max_rebase_period);
  powers_.resize(rebase_period_ + 1);
  for (std::int64_t n = 0; n <= rebase_period_; ++n) {
    powers_[n].c_n = c_pow(n);
    powers_[n].inverse = 1.0 / powers_[n].c_n;
  }
}

int FoxTraceTable::rebase(double* weights, const SlotStates& slots) {
  // Bring every trace to this step, drop the negligible ones, and restart the accumulators.
  int dropped_in_slots = 0;
  std::size_t kept = 0;
  constexpr std::size_t ahead = 8;  // the weights of traces soon caught up, scattered over n_w
  for (std::size_t k = 0; k < std::min(ahead, traces_.size()); ++k)
    __builtin_prefetch(&weights[traces_[k].weight]);
  for (std::size_t k = 0; k < traces_.size(); ++k) {
    if (k + ahead < traces_.size()) __builtin_prefetch(&weights[traces_[k + ahead].weight]);
    Trace t = traces_[k];
    const int unit = t.owner;
    if (unit < 0) {
      catch_up(t, weights);
    } else {
      t.state = {slots.stage[unit], slots.xi[unit]};
    }
    if (std::abs(t.state.xi) < drop_threshold && std::abs(t.state.stage) < drop_threshold) {
      if (unit >= 0) {
        slots.xi[unit] = 0.0;
        slots.stage[unit] = 0.0;
        slots.trace[unit] = -1;
        ++dropped_in_slots;
      }
      continue;
    }
    t.p = 0.0;
    t.q = 0.0;
    t.inverse = 1.0;
    if (unit >= 0) slots.trace[unit] = static_cast<std::int32_t>(kept);
    traces_[kept++] = t;
  }
  traces_.resize(kept);
  std::size_t num_buckets = min_buckets_;
  while (num_buckets < 4 * kept && num_buckets < index_.capacity()) num_buckets *= 2;
  index_traces(num_buckets);
  base_ = step_;
  p_ = 0.0;
  q_ = 0.0;
  return dropped_in_slots;
}

void FoxTraceTable::catch_up_all(double* weights) {
  for (Trace& t : traces_)
    if (t.owner < 0) catch_up(t, weights);
}

void FoxTraceTable::clear() {
  traces_.clear();
  index_traces(min_buckets_);
  step_ = 0;
  base_ = 0;
  p_ = 0.0;
  q_ = 0.0;
}

void FoxTraceTable::index_traces(std::size_t num_buckets) {
  index_.assign(num_buckets, Bucket{0, -1});
  index_shift_ = 64;
  for (std::size_t n = num_buckets; n > 1; n /= 2) --index_shift_;
  const std::size_t mask = num_buckets - 1;
  for (std::size_t k = 0; k < traces_.size(); ++k) {
    std::size_t b = bucket(traces_[k].weight);
    while (index_[b].trace >= 0) b = (b + 1) & mask;
    index_[b] = {traces_[k].weight, static_cast<std::int32_t>(k)};
  }
}

}  // namespace dyson::runtime::fox
