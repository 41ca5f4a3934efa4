// Random valid DND programs (tests/fuzz/dnd_generator.hpp) from fixed seeds: each must check
// without errors and emit the same C++ twice, and a sample must build into a simulator that
// runs, exits 0 and writes a trace. The fuzz target dnd_programs explores the same generator
// from fuzzer bytes; this is its seeded, always-run half.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "compiler/driver/compilation.hpp"
#include "tests/fuzz/dnd_generator.hpp"
#include "tests/support/dyson_run.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

std::string program_for(std::uint64_t seed) {
  dyson::fuzz::SeededChoices choices(seed);
  return dyson::fuzz::generate_program(choices);
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

struct Emitted {
  std::string cpp;
  std::string diagnostics;
  bool ok = false;
};

// One fresh Compilation, as `dyson emit` runs it.
Emitted emit(const fs::path& file) {
  dyson::compiler::CompileOptions options;
  options.library_path = {fs::path(DYSON_SOURCE_DIR) / "lib"};
  dyson::compiler::Compilation compilation(options);
  Emitted result;
  if (compilation.load(file) && compilation.check()) {
    if (auto network = compilation.network()) {
      result.cpp = compilation.emit(*network);
      result.ok = true;
    }
  }
  std::ostringstream text;
  compilation.diagnostics().print(text);
  result.diagnostics = text.str();
  result.ok = result.ok && !compilation.diagnostics().has_errors();
  return result;
}

constexpr std::uint64_t kSeeds = 300;

TEST(GeneratedPrograms, CheckAndEmitTheSameCppTwice) {
  WorkDirectory work;
  const fs::path file = work.file("generated.dnd");
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const std::string program = program_for(seed);
    ASSERT_EQ(program, program_for(seed)) << "the generator is not deterministic, seed " << seed;
    write(file, program);
    const Emitted first = emit(file);
    ASSERT_TRUE(first.ok) << "seed " << seed << ":\n" << program << "\n" << first.diagnostics;
    const Emitted second = emit(file);
    ASSERT_TRUE(second.ok) << "seed " << seed << ":\n" << second.diagnostics;
    ASSERT_EQ(first.cpp, second.cpp) << "seed " << seed << ": two emits differ\n" << program;
  }
}

// A sample built and run for 0.2 s of simulated time: 4 g++ builds, about 10 s each.
TEST(GeneratedPrograms, SampleBuildsAndRuns) {
  WorkDirectory work;
  for (const std::uint64_t seed : {3, 17, 42, 101}) {
    const std::string program = program_for(seed);
    const fs::path file = work.file("generated_" + std::to_string(seed) + ".dnd");
    const fs::path trace_file = work.file("generated_" + std::to_string(seed) + ".csv");
    write(file, program);
    const auto run = work.run(file.string(),
                              {"--until", "0.2", "--dt", "0.001", "--trace", trace_file.string()});
    EXPECT_EQ(run.exit_code, 0) << "seed " << seed << ":\n" << program << "\n" << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find("internal error"), std::string::npos) << "seed " << seed << ":\n"
                                                                         << run.stderr_text;
    if (run.exit_code != 0) continue;
    const auto trace = read_trace(trace_file);
    EXPECT_EQ(trace.rows.size(), 201u) << "seed " << seed;
    EXPECT_GT(trace.columns.size(), 1u) << "seed " << seed;
  }
}

}  // namespace
