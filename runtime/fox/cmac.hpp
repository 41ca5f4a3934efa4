// The CMAC addressing of a FOX unit (thesis chapter 3; docs/fox.md, "Addressing"): quantise each
// input, offset it by a per-input permutation of displacements, and hash each association unit's
// cell into the unit's table of n_w physical weights. Exactly n_a weights are addressed for any
// input; nearby inputs share most of them (local generalisation).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dyson::runtime::fox {

// splitmix64's output function (Steele, Lea & Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): a bijective, well-mixed 64-bit integer hash.
inline std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The golden ratio's 64-bit fraction: splitmix64's increment, and the hash's per-input offset.
inline constexpr std::uint64_t golden_gamma = 0x9e3779b97f4a7c15ULL;

// One input of a CMAC: its range and its number of quantisation steps.
struct FoxInput {
  double min = 0.0;
  double max = 1.0;
  int resolution = 100;  // res_j, quantisation steps over [min, max]
};

// The addressing of a CMAC, fixed once built. All methods are const and allocate nothing.
class CmacAddressing {
 public:
  static constexpr std::size_t max_inputs = 16;

  // `displacements`, when not empty, gives for each input j a permutation d_1j..d_naj of
  // 0..n_a-1 (the chapter 3 worked example injects them); otherwise they are drawn from `seed`.
  // Throws std::invalid_argument on a bad configuration (no input or more than max_inputs, an empty
  // or inverted range, resolution < 1, n_a < 1, n_w < 1 or >= 2^32, displacements that are not
  // permutations).
  CmacAddressing(std::vector<FoxInput> inputs, int num_association_units, std::size_t num_weights,
                 std::uint64_t seed, std::vector<std::vector<int>> displacements = {});

  std::size_t num_inputs() const { return inputs_.size(); }
  int num_association_units() const { return num_association_units_; }
  std::size_t num_weights() const { return num_weights_; }
  // d_ij: the displacement of association unit i (0-based) for input j.
  int displacement(int i, std::size_t j) const { return displacements_[j * na() + i]; }
  // The association unit i whose displacement d_ij for input j is d (the inverse permutation).
  int unit_with_displacement(std::size_t j, int d) const {
    return units_by_displacement_[j * na() + d];
  }

  // res_j.
  int resolution(std::size_t j) const { return quantisers_[j].resolution; }

  // q_j = floor(res_j (y_j - min_j) / (max_j - min_j)) after clipping y_j to [min_j, max_j],
  // and res_j - 1 at the top; a NaN input quantises to 0. Inline, as weight_index: a FOX unit
  // calls them every step.
  int quantise(std::size_t j, double y) const {
    // The quotient r is taken as a product with the reciprocal, r' = a (1 / range), which is
    // within 3 ulps of the division's r; unless an integer lies within 2^-48 r' of r', r and r'
    // have the same floor and the same place against 0 and res_j, so q_j is the division's
    // exactly. Otherwise (about once in 10^12 inputs) the division decides.
    const Quantiser& in = quantisers_[j];
    const double a = in.scale * (y - in.min);
    if (in.divide) return quantise_by_division(j, a);
    const double r = a * in.inverse_range;
    if (!(r >= 0.0)) return 0;  // below the range (floor(r) < 0 exactly when r < 0), or NaN
    if (r < in.scale) {
      const int q = static_cast<int>(r);  // truncation is floor for r >= 0
      // Both differences are exact (Sterbenz), or for q = 0, above is rounded, monotonically.
      const double margin = r * 0x1p-48, below = r - q, above = (q + 1) - r;
      if (below >= margin && above > margin) return q;
    } else if (r >= in.scale + in.scale * 0x1p-46) {  // then r is above res_j
      return in.resolution - 1;
    }
    return quantise_by_division(j, a);
  }
  // p_ij = floor((q_j + d_ij) / n_a) for every input j of association unit i.
  void cell(int i, const int* q, int* p) const;
  // hash(i, p_i1..p_iny) mod n_w (docs/fox.md, "Hash"): h <- mix(h xor v) over v = i, p_i1, ...,
  // p_iny, starting from a seed-derived value.
  std::uint32_t weight_index(int i, const int* p) const {
    std::uint64_t h = splitmix64_mix(hash_seed_ ^ static_cast<std::uint64_t>(i));
    for (std::size_t j = 0; j < num_inputs_; ++j)
      h = splitmix64_mix(h ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(p[j])) +
                              golden_gamma * (j + 1)));
    return static_cast<std::uint32_t>(modulo_weights(h));
  }
  // The n_a weight indices addressed by the quantised inputs q (one per association unit; two
  // units may hash to the same weight).
  void weight_indices(const int* q, std::uint32_t* indices) const;

 private:
  // Input j's quantisation, in the order quantise() reads it: two inputs a cache line.
  struct Quantiser {
    double min;
    double scale;          // res_j
    double inverse_range;  // 1 / (max_j - min_j)
    int resolution;
    bool divide;  // 1 / (max_j - min_j) is not a normal number: always divide
  };
  // floor(a / (max_j - min_j)) within 0..res_j - 1 (a NaN quotient: 0), by the division.
  int quantise_by_division(std::size_t j, double a) const;

  std::size_t na() const { return static_cast<std::size_t>(num_association_units_); }
  // h mod n_w without a division, exactly (Lemire, Kaser & Kurz, "Faster remainder by direct
  // computation", 2019: with M = floor((2^128 - 1) / n_w) + 1, h mod n_w is the high 64 bits of
  // ((M h) mod 2^128) n_w).
  std::uint64_t modulo_weights(std::uint64_t h) const {
    const uint128 low = modulo_multiplier_ * h;
    const uint128 bottom =
        (static_cast<uint128>(static_cast<std::uint64_t>(low)) * num_weights_) >> 64;
    const uint128 top = static_cast<uint128>(static_cast<std::uint64_t>(low >> 64)) * num_weights_;
    return static_cast<std::uint64_t>((bottom + top) >> 64);
  }
  __extension__ typedef unsigned __int128 uint128;  // GCC and Clang

  // What every step reads (quantise), first and in the object itself; the first n_y in use.
  alignas(64) std::array<Quantiser, max_inputs> quantisers_;
  std::size_t num_inputs_;
  int num_association_units_;
  std::size_t num_weights_;
  std::uint64_t hash_seed_;
  uint128 modulo_multiplier_ = 0;
  std::vector<int> displacements_;          // [j * n_a + i]
  std::vector<int> units_by_displacement_;  // [j * n_a + d]: the i with d_ij = d
  std::vector<FoxInput> inputs_;
};

}  // namespace dyson::runtime::fox
