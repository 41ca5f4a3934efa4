// Names and paths from outside DND are data, never code (docs/language.md, "Names from outside
// DND"): a URDF whose names try to inject C++ builds and simulates exactly as the same model with
// plain names, and sources, models, terrains, caches and traces in folders whose names hold
// spaces, quotes, `$()` and backticks work and run nothing.
#include "compiler/driver/compilation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/support/dyson_run.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_support::read_text;
using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

const char* kRunArgs[] = {"--until", "2", "--dt", "0.001"};

std::vector<std::string> run_args(const fs::path& trace) {
  std::vector<std::string> args(std::begin(kRunArgs), std::end(kRunArgs));
  args.insert(args.end(), {"--trace", trace.string()});
  return args;
}

// The generated C++ carries the hostile names only escaped: no quote of theirs survives.
TEST(OutsideNames, HostileUrdfNamesReachTheCodeOnlyEscaped) {
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  ASSERT_TRUE(c.load("tests/compiler/trace/hostile_names.dnd") && c.check());
  const auto network = c.network();
  ASSERT_TRUE(network);
  const std::string cpp = c.emit(*network);
  EXPECT_EQ(cpp.find("puts(\""), std::string::npos);
  EXPECT_EQ(cpp.find("\n#error"), std::string::npos);
  EXPECT_NE(cpp.find("puts(\\\"pwned\\\")"), std::string::npos);  // the parameter's name, escaped
}

// The pendulum whose joint, base link and contact point try to inject code swings exactly as
// the one with plain names: the same trace, bit for bit.
TEST(OutsideNames, HostileUrdfSimulatesAsThePlainOne) {
  WorkDirectory work;
  const auto plain = work.file("plain.csv"), hostile = work.file("hostile.csv");
  const auto a = work.run("tests/compiler/trace/plain_names.dnd", run_args(plain));
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  const auto b = work.run("tests/compiler/trace/hostile_names.dnd", run_args(hostile));
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  EXPECT_EQ(b.stderr_text.find("internal error"), std::string::npos) << b.stderr_text;
  const auto trace = read_trace(hostile);
  ASSERT_EQ(trace.rows.size(), 2001u);
  const auto pitch = trace.column("pitch");
  EXPECT_NEAR(pitch.front(), 0.5, 1e-12);  // released 0.5 rad from hanging
  EXPECT_NEAR(*std::min_element(pitch.begin(), pitch.end()), -0.5, 1e-3);  // swings through
  EXPECT_EQ(read_text(hostile), read_text(plain));
}

// A source, its model, its terrain, the simulator cache and the trace in folders whose names
// hold spaces, quotes, a newline, `$(...)`, backticks and a backslash: the run works, its trace
// is the plain run's, and nothing the names spell is executed.
TEST(OutsideNames, HostilePathsAreOnlyPaths) {
  WorkDirectory work;
  const std::string hostile = "a b 'q' \"dq\" $(touch pwned) `touch pwned` ;x\n\\ \xc3\xa9";
  const fs::path folder = work.file("src " + hostile);
  fs::create_directories(folder);
  const fs::path source_dir = fs::path(DYSON_SOURCE_DIR) / "tests/compiler";
  fs::copy_file(source_dir / "trace/plain_names.urdf", folder / ("model " + hostile + ".urdf"));
  fs::copy_file(source_dir / "golden/ramp.json", folder / ("terrain $(touch pwned) `x`.json"));
  // A DND string holds no '"' or newline: the model's name here does, so it is reached through
  // a folder of its own whose name does not.
  const fs::path model_dir = folder / "m $(touch pwned) `touch pwned` 'q'";
  fs::create_directories(model_dir);
  fs::copy_file(source_dir / "trace/plain_names.urdf", model_dir / "plain names.urdf");
  {
    std::ofstream dnd(folder / "plain names.dnd");
    dnd << "system Swing {\n"
           "  plant arm = urdf(\"m $(touch pwned) `touch pwned` 'q'/plain names.urdf\",\n"
           "                   terrain = \"terrain $(touch pwned) `x`.json\");\n"
           "  output pitch: real = arm.rod.pitch;\n"
           "  output spin: real = arm.rod.wy;\n"
           "  output tip_x: real = arm.tip.x;\n"
           "  output tip_z: real = arm.tip.z;\n"
           "}\n";
  }
  const auto plain = work.file("plain.csv");
  const auto a = work.run("tests/compiler/trace/plain_names.dnd", run_args(plain));
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  const auto trace = work.file("trace " + hostile + ".csv");
  const auto b = work.run((folder / "plain names.dnd").string(), run_args(trace),
                          work.file("cache " + hostile));
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  // The ramp starts at x = 2, beyond the swing: the terrain changes nothing here.
  EXPECT_EQ(read_text(trace), read_text(plain));
  for (const fs::path& where : {fs::path(DYSON_SOURCE_DIR), work.file(""), folder, model_dir}) {
    EXPECT_FALSE(fs::exists(where / "pwned")) << where;
  }
  for (const auto& entry : fs::recursive_directory_iterator(work.file(""))) {
    EXPECT_NE(entry.path().filename(), "pwned") << entry.path();
  }
}

// A graph whose file name starts with '-' is drawn into that file: Graphviz's `dot` is handed
// absolute paths, so neither the name nor its `.dot.partial` reads as one of dot's options.
TEST(OutsideNames, GraphFileNamedLikeAnOptionIsAFile) {
  WorkDirectory work;
  std::string command = "cd ";
  command += dyson::test_support::shell_quote(work.file("").string());
  command += " && ";
  command += dyson::test_support::shell_quote(DYSON_EXECUTABLE);
  command += " graph ";
  command += dyson::test_support::shell_quote(std::string(DYSON_SOURCE_DIR) +
                                              "/examples/pendulum/pendulum.dnd");
  command += " -o -Tpng.svg 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_NE(read_text(work.file("-Tpng.svg")).find("<svg"), std::string::npos);
}

}  // namespace
