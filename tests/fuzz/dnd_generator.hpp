// A generator of random *valid* DND programs, for the fuzz target dnd_programs and the test
// GeneratedPrograms: every program it writes must check without errors, emit the same C++ every
// time, and build and run as a simulator. Its decisions come from a ChoiceSource, so the same
// generator serves a seeded test (SeededChoices) and libFuzzer (ByteChoices).
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>

namespace dyson::fuzz {

// Where the generator's decisions come from.
class ChoiceSource {
 public:
  virtual ~ChoiceSource() = default;
  // A whole number in [0, n); n >= 1. Choice 0 is always the smallest program (a leaf, no more
  // items), so that an exhausted source ends the program soon.
  virtual std::uint64_t below(std::uint64_t n) = 0;

  int in_range(int lo, int hi) {  // lo..hi inclusive
    return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo + 1)));
  }
  bool one_in(std::uint64_t n) { return below(n) == n - 1; }  // false when exhausted
};

// Decisions from a seeded std::mt19937_64: the same seed gives the same program.
class SeededChoices final : public ChoiceSource {
 public:
  explicit SeededChoices(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t below(std::uint64_t n) override {
    return std::uniform_int_distribution<std::uint64_t>(0, n - 1)(engine_);
  }

 private:
  std::mt19937_64 engine_;
};

// Decisions read from fuzzer bytes, as LLVM's FuzzedDataProvider does: as many bytes as the
// range needs, reduced modulo n; zeros once the bytes run out.
class ByteChoices final : public ChoiceSource {
 public:
  ByteChoices(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint64_t below(std::uint64_t n) override {
    std::uint64_t value = 0;
    for (std::uint64_t range = n - 1; range > 0 && offset_ < size_; range >>= 8) {
      value = (value << 8) | data_[offset_++];
    }
    return value % n;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

// Bounds that keep programs small (well under 5 KB) and quick to compile.
struct GeneratorLimits {
  int modules = 3;          // modules before the system (each may instantiate earlier ones)
  int statements = 6;       // statements per module body, besides its inputs
  int depth = 3;            // expression nesting
  int machine_states = 3;   // states per machine
  int machine_nesting = 1;  // machines within states of machines
};

// A whole DND file: constants, imports of the block library, modules, and one `system` last.
std::string generate_program(ChoiceSource& choices, const GeneratorLimits& limits = {});

}  // namespace dyson::fuzz
