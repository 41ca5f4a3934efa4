// Sections of generated code: how definitions are grouped, how dyson build finds the sections, and
// that a network built from sections in parallel simulates exactly as the single file does.
#include "compiler/codegen/cpp_sections.hpp"
#include "compiler/codegen/cpp_emitter.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/simulator_build.hpp"
#include "compiler/version.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::codegen::Definition;
using dyson::compiler::codegen::plan_sections;
using dyson::compiler::codegen::section_begin;
using dyson::compiler::codegen::section_count;
using dyson::compiler::codegen::section_end;

// Cuts fall where the running cost passes each section's share, never inside a definition.
TEST(CppSections, PlanCutsAtEachShare) {
  const std::vector<Definition> defs{{"a", 10}, {"b", 10}, {"c", 10}, {"d", 10}, {"e", 20}};
  // 60 in all: two sections of about 30, the second from "d".
  EXPECT_EQ(plan_sections(defs, 30), (std::vector<std::size_t>{0, 3}));
  // 60 in all: three sections of about 20.
  EXPECT_EQ(plan_sections(defs, 20), (std::vector<std::size_t>{0, 2, 4}));
  // Less than two sections' worth stays one section.
  EXPECT_EQ(plan_sections(defs, 31), (std::vector<std::size_t>{0}));
}

// dyson build reads the number of sections from the lines that open them.
TEST(CppSections, CountReadsTheOpeningLines) {
  EXPECT_EQ(section_count("int f();\n"), 1u);
  const std::string code = "x\n" + section_begin(0) + "a\n" + section_end(0) + section_begin(1) +
                           "b\n" + section_end(1) + section_begin(2) + section_end(2) +
                           section_begin(0) + section_end(0);
  EXPECT_EQ(section_count(code), 3u);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The traces of a network's simulator built from the whole file and from a few sections (a small
// section cost), with the same run options.
std::vector<std::string> traces_whole_and_sectioned(const std::string& dnd_file,
                                                    const std::string& options) {
  const fs::path work = fs::path(DYSON_TEST_WORK_DIR) / "CppSections";
  fs::create_directories(work);
  EXPECT_EQ(setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1), 0);
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  EXPECT_TRUE(c.load(fs::path(DYSON_SOURCE_DIR) / dnd_file));
  EXPECT_TRUE(c.check());
  const auto network = c.network();
  if (!network) return {};
  const std::string whole =
      dyson::compiler::codegen::emit_cpp(*network, {dyson::compiler::kVersion});
  // A few sections: the definitions cost a fraction of the file's lines.
  const auto lines = static_cast<double>(std::count(whole.begin(), whole.end(), '\n'));
  const std::string sectioned = dyson::compiler::codegen::emit_cpp(
      *network, {.dyson_version = dyson::compiler::kVersion, .section_cost = lines / 30});
  EXPECT_EQ(section_count(whole), 1u);
  EXPECT_GE(section_count(sectioned), 3u);
  std::vector<std::string> traces;
  for (const auto* cpp : {&whole, &sectioned}) {
    const auto build = dyson::compiler::build_simulator(*cpp, "sections_test");
    const fs::path trace = work / ("trace" + std::to_string(traces.size()) + ".csv");
    // From the source folder, where the DND file's own paths (a course file) are relative to.
    const std::string command = "cd " + std::string(DYSON_SOURCE_DIR) + " && " +
                                build.executable.string() + " " + options + " --trace " +
                                trace.string() + " >/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    traces.push_back(read_file(trace));
    fs::remove(trace);
  }
  return traces;
}

// Sections change where functions are compiled, not what they compute: the traces are identical
// to the byte.
TEST(CppSections, SectionedBuildSimulatesTheSame) {
  const auto traces = traces_whole_and_sectioned("tests/compiler/trace/discrete_events.dnd",
                                                 "--until 3 --dt 0.001");
  ASSERT_EQ(traces.size(), 2u);
  EXPECT_GT(traces[0].size(), 1000u);
  EXPECT_EQ(traces[0], traces[1]);
}

// The same for the hopper, whose chaotic run shows the smallest difference: plant, machines and
// FOX units, two training iterations.
TEST(CppSections, SectionedHopperSimulatesTheSame) {
  const auto traces = traces_whole_and_sectioned(
      "examples/hopper/hopper.dnd",
      "--dt 0.001 --iterations 2 --iteration-time 20 --fail-when fell --trace-every 10 --quiet");
  ASSERT_EQ(traces.size(), 2u);
  EXPECT_GT(traces[0].size(), 10000u);
  EXPECT_EQ(traces[0], traces[1]);
}

}  // namespace
