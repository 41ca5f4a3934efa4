#include "runtime/fox/cmac.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dyson::runtime::fox {
namespace {

// A splitmix64 generator: portable, so that a seed gives the same permutations with any standard
// library (std::shuffle's and the distributions' algorithms are implementation-defined).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return splitmix64_mix(state_ += golden_gamma); }
  // Uniform in 0..n-1 (n small: the modulo bias is below 2^-50).
  std::uint64_t below(std::uint64_t n) { return next() % n; }

 private:
  std::uint64_t state_;
};

void check(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("FOX: " + message);
}

}  // namespace

CmacAddressing::CmacAddressing(std::vector<FoxInput> inputs, int num_association_units,
                               std::size_t num_weights, std::uint64_t seed,
                               std::vector<std::vector<int>> displacements)
    : num_inputs_(inputs.size()),
      num_association_units_(num_association_units),
      num_weights_(num_weights),
      inputs_(std::move(inputs)) {
  check(!inputs_.empty() && inputs_.size() <= max_inputs, "a unit needs 1 to 16 inputs");
  check(num_association_units_ >= 1, "n_a must be at least 1");
  check(num_weights_ >= 1 && num_weights_ < (std::uint64_t{1} << 32), "n_w must be in 1..2^32-1");
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    const FoxInput& in = inputs_[j];
    check(std::isfinite(in.min) && std::isfinite(in.max) && in.min < in.max,
          "input " + std::to_string(j) + " needs finite min < max");
    check(in.resolution >= 1, "input " + std::to_string(j) + " needs a resolution of at least 1");
  }
  // Displacements: a permutation of 0..n_a-1 per input, injected or drawn by Fisher-Yates.
  SplitMix64 rng(seed);
  displacements_.resize(inputs_.size() * na());
  check(displacements.empty() || displacements.size() == inputs_.size(),
        "displacements must be given for every input or for none");
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    int* d = &displacements_[j * na()];
    if (!displacements.empty()) {
      check(displacements[j].size() == na(),
            "input " + std::to_string(j) + " needs n_a displacements");
      std::vector<bool> seen(na(), false);
      for (std::size_t i = 0; i < na(); ++i) {
        const int v = displacements[j][i];
        check(v >= 0 && v < num_association_units_ && !seen[v],
              "the displacements of input " + std::to_string(j) +
                  " are not a permutation of 0..n_a-1");
        seen[v] = true;
        d[i] = v;
      }
    } else {
      for (std::size_t i = 0; i < na(); ++i) d[i] = static_cast<int>(i);
      for (std::size_t i = na() - 1; i > 0; --i) std::swap(d[i], d[rng.below(i + 1)]);
    }
  }
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    const FoxInput& in = inputs_[j];
    Quantiser& quantiser = quantisers_[j];
    quantiser.min = in.min;
    quantiser.scale = in.resolution;
    quantiser.inverse_range = 1.0 / (in.max - in.min);
    quantiser.resolution = in.resolution;
    quantiser.divide = !std::isnormal(quantiser.inverse_range);
  }
  hash_seed_ = rng.next();
  modulo_multiplier_ = ~uint128{0} / num_weights_ + 1;
  units_by_displacement_.resize(displacements_.size());
  for (std::size_t j = 0; j < inputs_.size(); ++j)
    for (int i = 0; i < num_association_units_; ++i)
      units_by_displacement_[j * na() + displacement(i, j)] = i;
}

int CmacAddressing::quantise_by_division(std::size_t j, double a) const {
  const FoxInput& in = inputs_[j];
  const double r = a / (in.max - in.min);  // the definition's r = res_j (y_j - min_j) / range
  if (!(r >= 0.0)) return 0;
  if (r >= in.resolution) return in.resolution - 1;
  return static_cast<int>(r);
}

void CmacAddressing::cell(int i, const int* q, int* p) const {
  for (std::size_t j = 0; j < inputs_.size(); ++j)
    p[j] = (q[j] + displacements_[j * na() + i]) / num_association_units_;
}

void CmacAddressing::weight_indices(const int* q, std::uint32_t* indices) const {
  int p[max_inputs];
  for (int i = 0; i < num_association_units_; ++i) {
    cell(i, q, p);
    indices[i] = weight_index(i, p);
  }
}

}  // namespace dyson::runtime::fox
