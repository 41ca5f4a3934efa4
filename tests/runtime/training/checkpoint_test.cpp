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
#include <string>
#include <vector>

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

// A network of two learners, for mismatches of names and sizes.
class TwoLearners final : public Network {
 public:
  TwoLearners(std::size_t a_size, std::size_t b_size, const char* b_name = "leg.k2",
              const char* network_name = "toy")
      : a_("leg.k1", a_size), b_(b_name, b_size), name_(network_name) {}
  const char* name() const override { return name_; }
  void bind_parameters(ParameterSource&) override {}
  std::size_t num_states() const override { return 0; }
  void initial_state(double*) const override {}
  std::span<const char* const> state_names() const override { return {}; }
  const PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double, const double*, PlantIO&) override {}
  void derivatives(double*) const override {}
  std::span<const SignalInfo> signals() const override { return {}; }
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

// The layout is the documented one: magic, version 1, name, little-endian counts.
TEST(Checkpoint, LayoutIsAsDocumented) {
  ScratchDirectory dir;
  TrainingToy network(2);
  network.learner().weights()[0] = 1.0;
  save_checkpoint(dir.file("c"), network, {1, 0, 0.5});
  const std::string bytes = read_text(dir.file("c"));
  // 8 magic + 4 version + 4+3 name + 8+8+8 progress + 4 count + 4+2 name + 8 size + 16 + 8 sum
  ASSERT_EQ(bytes.size(), 8u + 4 + 7 + 24 + 4 + 6 + 8 + 16 + 8);
  EXPECT_EQ(bytes.substr(0, 8), "DYSONCKP");
  EXPECT_EQ(bytes.substr(8, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(bytes.substr(12, 7), std::string("\x03\x00\x00\x00toy", 7));
  const std::string one = bytes.substr(bytes.size() - 24, 8);  // weight 0 = 1.0 = 0x3ff0...
  EXPECT_EQ(one, std::string("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8));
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
  future[8] = 2;
  refused("future.ckpt", future, "format version 2; this simulator reads version 1 (it is newer)");
  EXPECT_NE(load_error(dir.file("absent.ckpt"), saved).find("No such file or directory"),
            std::string::npos);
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
