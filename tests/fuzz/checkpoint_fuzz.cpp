// Fuzz target: any bytes as a checkpoint file, through load_checkpoint() into a small network of
// two FOX units, as a simulator's --resume (every setting must match) and --load (learning
// settings may differ) read it. The file is tried as given, and again with its last 8 bytes
// replaced by the right checksum, so that mutations reach the parsing behind the checksum. A bad
// file must come out as a RunError (what a simulator reports as the user's error) that leaves the
// network's weights untouched; a crash, an allocation the file's size does not justify, any
// other exception, or a refused load that changed weights is a finding.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "runtime/fox/unit.hpp"
#include "runtime/network.hpp"
#include "runtime/run_error.hpp"
#include "runtime/training/checkpoint.hpp"
#include "tests/fuzz/scratch_folder.hpp"

namespace {

namespace fox = dyson::runtime::fox;
namespace training = dyson::runtime::training;
using dyson::runtime::Learner;

// Two FOX units with other inputs, sizes and settings, and nothing else: all a checkpoint sees.
class FoxPair final : public dyson::runtime::Network {
 public:
  FoxPair()
      : first_(std::make_unique<fox::FoxUnit>("leg.k1",
                                              config({{-1.0, 1.0, 100}, {0.0, 2.0, 80}}, 64, 4))),
        second_(std::make_unique<fox::FoxUnit>("leg.k2", config({{-3.0, 3.0, 120}}, 32, 2))) {}
  static fox::FoxConfig config(std::vector<fox::FoxInput> inputs, std::size_t num_weights,
                               int num_association_units) {
    fox::FoxConfig c;
    c.inputs = std::move(inputs);
    c.num_weights = num_weights;
    c.num_association_units = num_association_units;
    c.dt = 0.01;
    c.time_constant = 0.4;
    c.alpha2 = 0.005;
    c.beta = 1e-5;
    return c;
  }
  const char* name() const override { return "robot"; }
  void bind_parameters(dyson::runtime::ParameterSource&) override {}
  std::size_t num_states() const override { return 0; }
  void initial_state(double*) const override {}
  std::span<const char* const> state_names() const override { return {}; }
  const dyson::runtime::PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double, const double*, dyson::runtime::PlantIO&) override {}
  void derivatives(double*) const override {}
  std::span<const dyson::runtime::SignalInfo> signals() const override { return {}; }
  std::span<Learner* const> learners() override { return learners_; }

 private:
  std::unique_ptr<fox::FoxUnit> first_, second_;
  std::array<Learner*, 2> learners_{first_.get(), second_.get()};
};

// Every weight's bits, to tell whether a refused load touched them.
std::vector<std::uint64_t> weight_bits(FoxPair& network) {
  std::vector<std::uint64_t> bits;
  for (Learner* learner : network.learners()) {
    for (double w : learner->weights()) bits.push_back(std::bit_cast<std::uint64_t>(w));
  }
  return bits;
}

void load(const std::string& path, bool weights_only) {
  // Built once (a FOX unit is slow to build under the sanitizers); zeroed before each load.
  static FoxPair network;
  for (Learner* learner : network.learners()) {
    for (double& w : learner->weights()) w = 0.0;
  }
  const std::vector<std::uint64_t> before = weight_bits(network);
  std::string warning;
  try {
    (void)training::load_checkpoint(path, network, &warning, weights_only);
  } catch (const dyson::runtime::RunError&) {
    if (weight_bits(network) != before) {
      std::fprintf(stderr, "checkpoint_fuzz: a refused checkpoint changed the weights\n");
      std::abort();
    }
  }
}

// FNV-1a 64 (checkpoint.hpp's checksum) of `size` bytes.
std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t size) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ULL;
  return hash;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dyson::fuzz::ScratchFolder folder;
  const std::string as_given = folder.write("as_given.ckpt", data, size).string();
  load(as_given, false);
  load(as_given, true);
  if (size < 8) return 0;
  std::vector<std::uint8_t> fixed(data, data + size);
  const std::uint64_t checksum = fnv1a64(data, size - 8);
  for (std::size_t i = 0; i < 8; ++i)
    fixed[size - 8 + i] = static_cast<std::uint8_t>(checksum >> (8 * i));
  const std::string summed = folder.write("summed.ckpt", fixed.data(), size).string();
  load(summed, false);
  load(summed, true);
  return 0;
}
