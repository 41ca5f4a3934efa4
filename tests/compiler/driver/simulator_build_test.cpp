// build_simulator (compiler/driver/simulator_build.hpp) in a cache shared by processes that
// build at once under a tiny bound (cache_directory.hpp): through `dyson build`, as a user
// meets it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "compiler/driver/cache_directory.hpp"
#include "tests/support/dyson_run.hpp"

namespace dyson::compiler {
namespace {

namespace fs = std::filesystem;
using test_support::shell_quote;
using test_support::WorkDirectory;

// Three `dyson build`s of the same network at once, beside two JIT runs of another whose code
// evicts whatever is not held: each gets a simulator that runs (the builds that lose the race
// to publish take the winner's), and the cache is left with no partial folder and at most the
// one simulator.
TEST(SimulatorBuild, ConcurrentBuildsUnderATinyBoundEachGetASimulator) {
  WorkDirectory work;
  const fs::path cache = work.file("cache");
  const std::string env = "DYSON_CACHE_DIR=" + shell_quote(cache.string()) + " DYSON_CACHE_SIZE=1 ";
  const std::string dyson = shell_quote(DYSON_EXECUTABLE);
  std::string script = "cd " + shell_quote(DYSON_SOURCE_DIR) + " && status=0; pids=";
  for (int i = 0; i < 3; ++i) {
    script += "; " + env + dyson + " build examples/pendulum/pendulum.dnd -o " +
              shell_quote(work.file("sim" + std::to_string(i)).string()) + " 2>>" +
              shell_quote(work.file("stderr.txt").string()) + " & pids=\"$pids $!\"";
  }
  for (int i = 0; i < 2; ++i) {
    script += "; " + env + dyson + " run examples/hopper/hopper.dnd --until 0.01 >/dev/null 2>>" +
              shell_quote(work.file("stderr.txt").string()) + " & pids=\"$pids $!\"";
  }
  script += "; for p in $pids; do wait $p || status=1; done; exit $status";
  EXPECT_EQ(std::system(script.c_str()), 0) << test_support::read_text(work.file("stderr.txt"));

  for (int i = 0; i < 3; ++i) {
    const std::string sim = work.file("sim" + std::to_string(i)).string();
    const std::string run = "cd " + shell_quote(DYSON_SOURCE_DIR) + " && " + shell_quote(sim) +
                            " --until 0.1 >/dev/null";
    EXPECT_EQ(std::system(run.c_str()), 0) << sim;
  }
  int simulators = 0;
  for (const auto& e : fs::recursive_directory_iterator(cache)) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(is_partial_name(name)) << "left behind: " << e.path();
    if (e.is_directory() && name != kJitFolder && e.path().parent_path() == cache) ++simulators;
  }
  EXPECT_LE(simulators, 1);
}

}  // namespace
}  // namespace dyson::compiler
