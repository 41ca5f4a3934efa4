#include "runtime/training/checkpoint.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <bit>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "runtime/fox/unit.hpp"
#include "runtime/run_error.hpp"
#include "tests/runtime/scratch_directory.hpp"
#include "tests/runtime/test_networks.hpp"

namespace dyson::runtime::training {
namespace {

using testing::read_text;
using testing::ScratchDirectory;
using testing::TrainingToy;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The RunError message of loading `path` into `network`, or "" if it loads.
std::string load_error(const std::string& path, Network& network) {
  try {
    load_checkpoint(path, network);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

// A network of nothing but learners: all a checkpoint sees.
class LearnersOnly : public Network {
 public:
  void bind_parameters(ParameterSource&) override {}
  std::size_t num_states() const override { return 0; }
  void initial_state(double*) const override {}
  std::span<const char* const> state_names() const override { return {}; }
  const PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double, const double*, PlantIO&) override {}
  void derivatives(double*) const override {}
  std::span<const SignalInfo> signals() const override { return {}; }
};

// A network of two learners, for mismatches of names and sizes.
class TwoLearners final : public LearnersOnly {
 public:
  TwoLearners(std::size_t a_size, std::size_t b_size, const char* b_name = "leg.k2",
              const char* network_name = "toy")
      : a_("leg.k1", a_size), b_(b_name, b_size), name_(network_name) {}
  const char* name() const override { return name_; }
  std::span<Learner* const> learners() override { return learners_; }
  testing::CountingLearner a_, b_;

 private:
  const char* name_;
  std::array<Learner*, 2> learners_{&a_, &b_};
};

std::vector<double> odd_values() {
  return {0.1,
          -0.0,
          5e-324,
          std::numeric_limits<double>::max(),
          -std::numeric_limits<double>::infinity(),
          std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}),  // a NaN with a payload
          1.0 / 3.0};
}

// Weights (any bit pattern) and the training progress come back bit-exactly.
TEST(Checkpoint, RoundTripIsBitExact) {
  ScratchDirectory dir;
  const std::string path = dir.file("weights.ckpt");
  TwoLearners saved(7, 3);
  const std::vector<double> values = odd_values();
  std::copy(values.begin(), values.end(), saved.a_.weights().begin());
  saved.b_.weights()[2] = 42.0;
  const TrainingProgress progress{17, 3, 299.5};
  save_checkpoint(path, saved, progress);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));

  TwoLearners loaded(7, 3);
  EXPECT_EQ(load_checkpoint(path, loaded), progress);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(loaded.a_.weights()[i]),
              std::bit_cast<std::uint64_t>(values[i]))
        << i;
  }
  EXPECT_EQ(loaded.b_.weights()[2], 42.0);
  // Saving what was loaded gives the same bytes.
  save_checkpoint(dir.file("again.ckpt"), loaded, progress);
  EXPECT_EQ(read_text(dir.file("again.ckpt")), read_text(path));
}

// The layout is the documented one: magic, version 2, name, little-endian counts, settings.
TEST(Checkpoint, LayoutIsAsDocumented) {
  ScratchDirectory dir;
  TrainingToy network(2);
  network.learner().weights()[0] = 1.0;
  save_checkpoint(dir.file("c"), network, {1, 0, 0.5});
  const std::string bytes = read_text(dir.file("c"));
  // 8 magic + 4 version + 4+3 name + 8+8+8 progress + 4 count + 4+2 name + 8 size
  // + 4 settings + (4+4 "rate" + 4+3 "0.1") + (4+4 "size" + 4+5 "fixed") + 16 + 8 sum
  ASSERT_EQ(bytes.size(), 8u + 4 + 7 + 24 + 4 + 6 + 8 + 4 + 15 + 17 + 16 + 8);
  EXPECT_EQ(bytes.substr(0, 8), "DYSONCKP");
  EXPECT_EQ(bytes.substr(8, 4), std::string("\x02\x00\x00\x00", 4));
  EXPECT_EQ(bytes.substr(12, 7), std::string("\x03\x00\x00\x00toy", 7));
  EXPECT_EQ(bytes.substr(8 + 4 + 7 + 24 + 4 + 6 + 8, 4 + 8 + 7),
            std::string("\x02\x00\x00\x00\x04\x00\x00\x00rate\x03\x00\x00\x00", 16) + "0.1");
  const std::string one = bytes.substr(bytes.size() - 24, 8);  // weight 0 = 1.0 = 0x3ff0...
  EXPECT_EQ(one, std::string("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8));
}

// A version 1 checkpoint (no configurations) of the same layout otherwise: written by hand.
std::string version_one_checkpoint(double weight0) {
  std::string bytes = "DYSONCKP";
  const auto integer = [&](std::uint64_t value, int size) {
    for (int i = 0; i < size; ++i) bytes += static_cast<char>(value >> (8 * i) & 0xff);
  };
  integer(1, 4);
  integer(3, 4);
  bytes += "toy";
  integer(5, 8);
  integer(2, 8);
  integer(std::bit_cast<std::uint64_t>(1.5), 8);
  integer(1, 4);
  integer(2, 4);
  bytes += "k1";
  integer(2, 8);
  integer(std::bit_cast<std::uint64_t>(weight0), 8);
  integer(0, 8);
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a 64
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  integer(hash, 8);
  return bytes;
}

// Version 1 files still load (names and sizes checked), with a warning that the configuration
// could not be.
TEST(Checkpoint, VersionOneLoadsWithWarning) {
  ScratchDirectory dir;
  const std::string path = dir.file("old.ckpt");
  write_text(path, version_one_checkpoint(2.5));
  TrainingToy network(2);
  std::string warning;
  EXPECT_EQ(load_checkpoint(path, network, &warning), (TrainingProgress{5, 2, 1.5}));
  EXPECT_EQ(network.learner().weights()[0], 2.5);
  EXPECT_NE(warning.find("format version 1, which records no learner configuration"),
            std::string::npos)
      << warning;
  TrainingToy bigger(3);
  EXPECT_NE(load_error(path, bigger).find("learner 'k1' has 2 weights there, but 3"),
            std::string::npos);
}

// Every kind of damage is refused with a message naming the file and the problem, and leaves
// the network's weights untouched.
TEST(Checkpoint, DamagedFilesAreRefused) {
  ScratchDirectory dir;
  const std::string good = dir.file("good.ckpt");
  TrainingToy saved(3);
  saved.learner().weights()[1] = 5.0;
  save_checkpoint(good, saved, {2, 0, 1.0});
  const std::string bytes = read_text(good);

  const auto refused = [&](const std::string& name, const std::string& content,
                           const std::string& expected) {
    const std::string path = dir.file(name);
    write_text(path, content);
    TrainingToy target(3);
    target.learner().weights()[1] = -1.0;
    const std::string message = load_error(path, target);
    EXPECT_NE(message.find(path), std::string::npos) << name << ": " << message;
    EXPECT_NE(message.find(expected), std::string::npos) << name << ": " << message;
    EXPECT_EQ(target.learner().weights()[1], -1.0) << name;
  };
  std::string flipped = bytes;
  flipped[bytes.size() - 12] ^= 0x01;  // a bit of a weight
  refused("flipped.ckpt", flipped, "corrupt");
  refused("truncated.ckpt", bytes.substr(0, bytes.size() - 5), "corrupt or truncated");
  refused("short.ckpt", bytes.substr(0, 10), "not a Dyson checkpoint");
  refused("empty.ckpt", "", "not a Dyson checkpoint");
  refused("text.ckpt", "time,x\n0,1\n", "not a Dyson checkpoint");
  std::string future = bytes;
  future[8] = 3;
  refused("future.ckpt", future,
          "format version 3; this simulator reads versions 1 to 2 (it is newer)");
  EXPECT_NE(load_error(dir.file("absent.ckpt"), saved).find("No such file or directory"),
            std::string::npos);
}

// A learner count, or a setting count, larger than the file could hold is refused as truncated
// before anything is allocated for it, however well the checksum matches (found by
// tests/fuzz/checkpoint_fuzz.cpp: 2^32 - 1 learners made it allocate 100 GB).
TEST(Checkpoint, CountsBeyondTheFileAreRefusedBeforeAllocating) {
  ScratchDirectory dir;
  const std::string good = dir.file("good.ckpt");
  TrainingToy saved(3);
  save_checkpoint(good, saved, {});
  const std::string bytes = read_text(good);
  // The learner count follows magic, version, the name "toy" and the progress.
  constexpr std::size_t count_at = 8 + 4 + 4 + 3 + 24;
  ASSERT_EQ(bytes.substr(count_at, 4), std::string("\x01\x00\x00\x00", 4));
  std::string huge = bytes;
  huge.replace(count_at, 4, "\xff\xff\xff\xff");
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a 64 of all but the checksum
  for (std::size_t i = 0; i + 8 < huge.size(); ++i) {
    hash ^= static_cast<unsigned char>(huge[i]);
    hash *= 1099511628211ULL;
  }
  for (int i = 0; i < 8; ++i) {
    huge[huge.size() - 8 + static_cast<std::size_t>(i)] = static_cast<char>(hash >> (8 * i));
  }
  write_text(dir.file("huge.ckpt"), huge);
  TrainingToy target(3);
  EXPECT_NE(load_error(dir.file("huge.ckpt"), target).find("is truncated"), std::string::npos)
      << load_error(dir.file("huge.ckpt"), target);
}

// A checkpoint of another network, other learner names or other sizes is refused.
TEST(Checkpoint, MismatchedNetworkIsRefused) {
  ScratchDirectory dir;
  const std::string path = dir.file("two.ckpt");
  TwoLearners saved(4, 2);
  save_checkpoint(path, saved, {});

  TwoLearners other_network(4, 2, "leg.k2", "biped");
  EXPECT_NE(load_error(path, other_network).find("is for network 'toy', not 'biped'"),
            std::string::npos)
      << load_error(path, other_network);
  TwoLearners renamed(4, 2, "leg.k3");
  EXPECT_NE(load_error(path, renamed)
                .find("has the learners 'leg.k1', 'leg.k2'; network 'toy' has 'leg.k1', 'leg.k3'"),
            std::string::npos)
      << load_error(path, renamed);
  TwoLearners resized(4, 5);
  EXPECT_NE(load_error(path, resized)
                .find("learner 'leg.k2' has 2 weights there, but 5 in network 'toy'"),
            std::string::npos)
      << load_error(path, resized);
  TrainingToy one_learner(4, "leg.k1");
  EXPECT_NE(load_error(path, one_learner).find("network 'toy' has 'leg.k1'"), std::string::npos)
      << load_error(path, one_learner);
}

// A network of one FOX unit, 'balance', built from a configuration.
class FoxNetwork final : public LearnersOnly {
 public:
  explicit FoxNetwork(const fox::FoxConfig& config)
      : unit_(std::make_unique<fox::FoxUnit>("balance", config)) {}
  const char* name() const override { return "robot"; }
  std::span<Learner* const> learners() override { return learners_; }
  fox::FoxUnit& unit() { return *unit_; }

 private:
  std::unique_ptr<fox::FoxUnit> unit_;
  std::array<Learner*, 1> learners_{unit_.get()};
};

fox::FoxConfig balance_config() {
  fox::FoxConfig config;
  config.inputs = {{-1.0, 1.0, 100}, {0.0, 2.0, 80}};
  config.num_weights = 5000;
  config.dt = 0.01;
  config.time_constant = 0.4;
  config.alpha2 = 0.005;
  config.beta = 1e-5;
  return config;
}

// Weights saved by a FOX unit load into one configured the same, bit-exactly.
TEST(Checkpoint, SameFoxConfigurationLoads) {
  ScratchDirectory dir;
  const std::string path = dir.file("w.fox");
  FoxNetwork saved(balance_config());
  saved.unit().weights()[17] = 0.25;
  saved.unit().weights()[4999] = -3.0;
  save_checkpoint(path, saved, {3, 1, 2.0});
  FoxNetwork loaded(balance_config());
  EXPECT_EQ(load_error(path, loaded), "");
  EXPECT_EQ(loaded.unit().weights()[17], 0.25);
  EXPECT_EQ(loaded.unit().weights()[4999], -3.0);
}

// Each kind of difference in a FOX unit's configuration is refused, naming the learner and the
// first setting that differs, with both values; the weights stay untouched.
TEST(Checkpoint, OtherFoxConfigurationIsRefused) {
  ScratchDirectory dir;
  const std::string path = dir.file("w.fox");
  FoxNetwork saved(balance_config());
  saved.unit().weights()[0] = 1.0;
  save_checkpoint(path, saved, {});
  using Change = void (*)(fox::FoxConfig&);
  const std::vector<std::pair<Change, std::string>> cases = {
      {[](fox::FoxConfig& c) { c.num_association_units = 16; },
       "n_a is 20 in the checkpoint, 16 in this network"},
      {[](fox::FoxConfig& c) { c.seed = 7; }, "seed is 1 in the checkpoint, 7 in this network"},
      {[](fox::FoxConfig& c) { c.inputs[1].resolution = 60; },
       "input 2 is in [0, 2] / 80 in the checkpoint, in [0, 2] / 60 in this network"},
      {[](fox::FoxConfig& c) { c.inputs[0].max = 2.0; },
       "input 1 is in [-1, 1] / 100 in the checkpoint, in [-1, 2] / 100 in this network"},
      {[](fox::FoxConfig& c) { c.inputs.pop_back(); },
       "the number of inputs is 2 in the checkpoint, 1 in this network"},
      {[](fox::FoxConfig& c) { c.num_weights = 4000; },
       "weights is 5000 in the checkpoint, 4000 in this network"},
      {[](fox::FoxConfig& c) { c.dt = 0.005; },
       "the control period is 0.01 s in the checkpoint, 0.005 s in this network"},
      {[](fox::FoxConfig& c) { c.time_constant = 0.5; },
       "t_max is 0.4 s in the checkpoint, 0.5 s in this network"},
      {[](fox::FoxConfig& c) { c.profile = fox::EligibilityProfile::first_order; },
       "the eligibility is second order (t_max) in the checkpoint, first order (tau) in this "
       "network"},
      {[](fox::FoxConfig& c) { c.alpha2 = 0.01; },
       "alpha2 is 0.005 in the checkpoint, 0.01 in this network"},
      {[](fox::FoxConfig& c) { c.alpha1 = 0.2; },
       "alpha1 is 5e-05 in the checkpoint, 0.2 in this network"},
      {[](fox::FoxConfig& c) { c.beta = 0.0; },
       "beta is 1e-05 in the checkpoint, 0 in this network"},
      {[](fox::FoxConfig& c) { c.output_min = -2.0; }, "min is -inf in the checkpoint, -2 in this"},
      {[](fox::FoxConfig& c) { c.output_max = 3.0; }, "max is inf in the checkpoint, 3 in this"},
      {[](fox::FoxConfig& c) { c.gating = fox::FoxGating::error; },
       "gate_error is false in the checkpoint, true in this network"},
      {[](fox::FoxConfig& c) { c.gate_trigger = fox::FoxGateTrigger::rising_edge; },
       "gate_edge is false in the checkpoint, true in this network"},
      {[](fox::FoxConfig& c) { c.sample_and_hold = true; },
       "hold is false in the checkpoint, true in this network"},
      {[](fox::FoxConfig& c) {
         c.displacements.assign(2, std::vector<int>(20));
         for (auto& d : c.displacements) std::iota(d.begin(), d.end(), 0);
       },
       "displacements is drawn from the seed in the checkpoint, given (digest "},
  };
  for (const auto& [change, expected] : cases) {
    fox::FoxConfig config = balance_config();
    change(config);
    FoxNetwork target(config);
    const std::string message = load_error(path, target);
    EXPECT_NE(message.find("checkpoint '" + path + "': learner 'balance': " + expected),
              std::string::npos)
        << message;
    EXPECT_EQ(target.unit().weights()[0], 0.0) << expected;
  }
}

// --load takes weights into a unit that learns differently (another rate, eligibility or gate)
// with a warning that names each difference; what gives the weights their meaning (inputs, n_a,
// the seed, the outputs' range) must still match. --resume (weights_only false) refuses both.
TEST(Checkpoint, LoadOfWeightsAllowsOtherLearningSettingsWithAWarning) {
  ScratchDirectory dir;
  const std::string path = dir.file("w.fox");
  FoxNetwork saved(balance_config());
  saved.unit().weights()[3] = 0.5;
  save_checkpoint(path, saved, {});
  fox::FoxConfig slower = balance_config();
  slower.alpha2 = 0.001;
  slower.time_constant = 0.8;
  FoxNetwork target(slower);
  std::string warning;
  EXPECT_NO_THROW(load_checkpoint(path, target, &warning, true));
  EXPECT_EQ(target.unit().weights()[3], 0.5);
  EXPECT_NE(warning.find("learner 'balance': t_max is 0.4 s in the checkpoint, 0.8 s in this "
                         "network; learner 'balance': alpha2 is 0.005 in the checkpoint, 0.001 "
                         "in this network"),
            std::string::npos)
      << warning;
  FoxNetwork resumed(slower);
  EXPECT_THROW(load_checkpoint(path, resumed, &warning, false), RunError);
  fox::FoxConfig other = balance_config();
  other.num_association_units = 16;
  FoxNetwork structural(other);
  EXPECT_THROW(load_checkpoint(path, structural, &warning, true), RunError);
  EXPECT_EQ(structural.unit().weights()[3], 0.0);
}

// Any learner's configuration is compared: a value, a setting more or less.
TEST(Checkpoint, OtherLearnerSettingsAreRefused) {
  ScratchDirectory dir;
  const std::string path = dir.file("toy.ckpt");
  TrainingToy saved(2);
  save_checkpoint(path, saved, {});
  TrainingToy faster(2);
  faster.learner().settings[0].value = "0.2";
  EXPECT_NE(load_error(path, faster)
                .find("learner 'k1': rate is 0.1 in the checkpoint, 0.2 in "
                      "this network"),
            std::string::npos)
      << load_error(path, faster);
  TrainingToy more(2);
  more.learner().settings.push_back({"extra", "1"});
  EXPECT_NE(
      load_error(path, more).find("this network has extra = 1, which the checkpoint does not"),
      std::string::npos)
      << load_error(path, more);
  TrainingToy fewer(2);
  fewer.learner().settings.pop_back();
  EXPECT_NE(load_error(path, fewer)
                .find("the checkpoint has size = fixed, which this network does "
                      "not"),
            std::string::npos)
      << load_error(path, fewer);
}

// A write that fails (the file-size limit, as a full disk) is a RunError naming the file, and
// leaves the previous checkpoint whole and no partial file.
TEST(Checkpoint, FullDiskLeavesOldCheckpointIntact) {
  ScratchDirectory dir;
  const std::string path = dir.file("weights.ckpt");
  TrainingToy small(4);
  small.learner().weights()[0] = 7.0;
  save_checkpoint(path, small, {1, 1, 2.0});
  const std::string old_bytes = read_text(path);

  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit limit = old_limit;
  limit.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  TrainingToy big(100000);  // 800 kB of weights
  std::string message;
  try {
    save_checkpoint(path, big, {2, 0, 3.0});
  } catch (const RunError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_NE(message.find("cannot write checkpoint '" + path + "'"), std::string::npos) << message;
  EXPECT_EQ(read_text(path), old_bytes);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  TrainingToy reloaded(4);
  EXPECT_EQ(load_checkpoint(path, reloaded), (TrainingProgress{1, 1, 2.0}));
  EXPECT_EQ(reloaded.learner().weights()[0], 7.0);
}

}  // namespace
}  // namespace dyson::runtime::training
