// docs/tutorial.md, run as a student would: every ```sh block, in order, from a folder that has
// `build` and `examples` where the repository has them; then each result the text states,
// checked against the files the commands wrote (and, where it can be, against the physics).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/dyson_run.hpp"

namespace dyson::examples {
namespace {

namespace fs = std::filesystem;
using test_support::read_text;
using test_support::read_trace;
using test_support::shell_quote;
using test_support::WorkDirectory;

// The tutorial's ```sh blocks, as one script.
std::string tutorial_commands() {
  std::istringstream in(read_text(fs::path(DYSON_SOURCE_DIR) / "docs/tutorial.md"));
  std::string line, script;
  bool in_block = false;
  while (std::getline(in, line)) {
    if (!in_block && line == "```sh") {
      in_block = true;
    } else if (in_block && line == "```") {
      in_block = false;
    } else if (in_block) {
      script += line + "\n";
    }
  }
  return script;
}

// A CSV file's rows after the header, split at commas.
std::vector<std::vector<std::string>> rows(const fs::path& csv) {
  std::istringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<std::string>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream cell_in(line);
    std::string cell;
    while (std::getline(cell_in, cell, ',')) cells.push_back(cell);
    out.push_back(cells);
  }
  return out;
}

// The PD-held pendulum's rest angle: kp (ref - theta) = m g l sin(theta), m g l = 4.905 N m.
double rest_angle(double kp, double ref) {
  double theta = ref;
  for (int i = 0; i < 50; ++i) {
    theta -= (kp * (ref - theta) - 4.905 * std::sin(theta)) / (-kp - 4.905 * std::cos(theta));
  }
  return theta;
}

class Tutorial : public ::testing::Test {
 protected:
  // Runs the whole tutorial once for all the tests below.
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(DYSON_TEST_WORK_DIR) / ("tutorial_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const fs::path build = fs::path(DYSON_EXECUTABLE).parent_path().parent_path();
    fs::create_directory_symlink(build, *dir_ / "build");
    fs::create_directory_symlink(fs::path(DYSON_SOURCE_DIR) / "examples", *dir_ / "examples");
    std::ofstream(*dir_ / "tutorial.sh") << "set -euo pipefail\n" << tutorial_commands();
    const std::string command = "cd " + shell_quote(dir_->string()) +
                                " && DYSON_CACHE_DIR=" + shell_quote(DYSON_TEST_CACHE_DIR) +
                                " bash tutorial.sh > out.txt 2> err.txt";
    status_ = std::system(command.c_str());
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure()) fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path file(const std::string& name) { return *dir_ / "results/tutorial" / name; }
  // Runs one more command (not in the tutorial) from the same folder.
  static int run(const std::string& arguments) {
    const std::string command = "cd " + shell_quote(dir_->string()) +
                                " && DYSON_CACHE_DIR=" + shell_quote(DYSON_TEST_CACHE_DIR) +
                                " build/bin/dyson " + arguments + " >> out.txt 2>> err.txt";
    return std::system(command.c_str());
  }
  static std::string output() { return read_text(*dir_ / "out.txt"); }
  static std::string errors() { return read_text(*dir_ / "err.txt"); }

  static fs::path* dir_;
  static int status_;
};

fs::path* Tutorial::dir_ = nullptr;
int Tutorial::status_ = -1;

TEST_F(Tutorial, EveryCommandRuns) {
  EXPECT_EQ(status_, 0) << errors();
  EXPECT_GT(tutorial_commands().size(), 1000u);
  for (const char* picture : {"pd.svg", "swing_up.svg", "pd_module.svg", "pd_block.svg",
                              "feedforward.svg", "ff_error.png"}) {
    EXPECT_TRUE(fs::exists(file(picture)) && fs::file_size(file(picture)) > 1000) << picture;
  }
  EXPECT_NE(read_text(file("pd.svg")).find("hinge.torque"), std::string::npos);
  EXPECT_NE(read_text(file("swing_up.svg")).find(">balance<"), std::string::npos);
  EXPECT_NE(read_text(file("pd_module.svg")).find("pd: PD"), std::string::npos);
  EXPECT_NE(read_text(file("pd_block.svg")).find("module PD"), std::string::npos);
  EXPECT_NE(read_text(file("feedforward.svg")).find("fox ff"), std::string::npos);
}

// Step 1: the PD law's steady-state error under gravity, 0.404 rad at kp = 20 and 0.472 at 80.
TEST_F(Tutorial, ThePdPendulumRestsWhereGravityBalancesTheGain) {
  const auto pd = read_trace(file("pd.csv")), pd80 = read_trace(file("pd80.csv"));
  EXPECT_NEAR(pd.column("theta").back(), rest_angle(20, 0.5), 1e-4);
  EXPECT_NEAR(pd.column("theta").back(), 0.4037, 1e-4);
  EXPECT_NEAR(pd80.column("theta").back(), rest_angle(80, 0.5), 1e-4);
  EXPECT_NEAR(pd80.column("error").back(), 0.028, 5e-4);
}

// Steps 2 and 3: caught at 4.23 s, upright at 10 s; held_up 3 s after the catch, exactly.
TEST_F(Tutorial, TheMachineSwingsThePendulumUpAndTheTimerIsExact) {
  const auto swing = read_trace(file("swing.csv"));
  const auto time = swing.column("time"), balancing = swing.column("balancing");
  double caught = -1;
  for (std::size_t i = 0; i < time.size() && caught < 0; ++i) {
    if (balancing[i] == 1) caught = time[i];
  }
  EXPECT_NEAR(caught, 4.23, 1e-9);
  EXPECT_LT(std::abs(swing.column("from_top").back()), 1e-6);
  EXPECT_NEAR(std::abs(swing.column("theta").back()), std::numbers::pi, 1e-6);
  const auto summary = rows(file("swing_summary.csv"));
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0][2], "succeeded");
  const double held = std::stod(summary[0][1]);
  EXPECT_NEAR(held, 7.228, 1e-9);
  // The catch lies on the 1 ms grid (the 10 ms trace shows it at the next row).
  EXPECT_GT(held - 3, caught - 0.01);
  EXPECT_LE(held - 3, caught);
}

// Step 4: the library module's pendulum traces the same bytes as step 1's.
TEST_F(Tutorial, TheLibraryModuleGivesTheSameTrace) {
  EXPECT_NE(output().find("identical"), std::string::npos);
  EXPECT_EQ(read_text(file("pd.csv")), read_text(file("pd_module.csv")));
}

// Step 5: the gated unit's error halves per iteration, from 0.107 to 0.0003 rad; learned torque
// near gravity's at 1.2 rad; ungated at 0.5 still 0.018 rad; at 40 it oscillates.
TEST_F(Tutorial, TheFoxUnitLearnsTheGravityFeedForward) {
  const auto summary = rows(file("ff_summary.csv"));
  ASSERT_EQ(summary.size(), 10u);
  std::vector<double> error, learned;
  for (const auto& r : summary) {
    error.push_back(std::stod(r[3]));
    learned.push_back(std::stod(r[4]));
  }
  EXPECT_NEAR(error.front(), 0.107, 5e-4);
  for (std::size_t i = 1; i < error.size(); ++i) {
    EXPECT_LT(error[i], 0.7 * error[i - 1]) << i + 1;
    EXPECT_GT(error[i], 0) << i + 1;
  }
  EXPECT_NEAR(error.back(), 0.0003, 5e-5);
  EXPECT_NEAR(learned.back(), 4.554, 5e-4);
  EXPECT_NEAR(learned.back(), 4.905 * std::sin(1.2 - error.back()), 0.03);

  const auto ungated = rows(file("ff_ungated.csv"));
  ASSERT_EQ(ungated.size(), 10u);
  EXPECT_NEAR(std::stod(ungated.back()[3]), 0.018, 5e-4);

  const auto fast = rows(file("ff_fast.csv"));
  ASSERT_EQ(fast.size(), 10u);
  for (std::size_t i = 0; i < fast.size(); ++i) {
    const double e = std::stod(fast[i][3]), y = std::stod(fast[i][4]);
    if (i % 2 == 0) {
      EXPECT_NEAR(y, 10, 1e-9) << i + 1;  // the upper limit
      EXPECT_LT(e, -0.15) << i + 1;
    } else {
      EXPECT_LT(y, -6) << i + 1;
      EXPECT_GT(e, 0.25) << i + 1;
    }
  }
}

// What step 5 says without running it in a block: 0.205 rad without learning; res = 10 shares
// weights between set points and ends 5 times worse (0.0014 rad).
TEST_F(Tutorial, TheFoxUnitsAlternativesAsStated) {
  const std::string common =
      "run examples/tutorial/feedforward.dnd --iterations 10 --iteration-time 6 "
      "--summary-signals error --summary ";
  ASSERT_EQ(run(common + shell_quote(file("frozen.csv").string()) + " --no-learning"), 0)
      << errors();
  EXPECT_NEAR(std::stod(rows(file("frozen.csv")).back()[3]), 0.205, 5e-4);
  ASSERT_EQ(run(common + shell_quote(file("coarse.csv").string()) + " --set res=10"), 0)
      << errors();
  const double coarse = std::stod(rows(file("coarse.csv")).back()[3]);
  EXPECT_NEAR(coarse, 0.0014, 1e-4);
  EXPECT_GT(coarse, 4 * std::stod(rows(file("ff_summary.csv")).back()[3]));
}

// Step 7: frozen weights hold each set point within 0.0005 rad, within 0.04 N m of gravity's
// torque; training on from the checkpoint goes on improving.
TEST_F(Tutorial, TheCheckpointHoldsWhatWasLearned) {
  const auto frozen = read_trace(file("ff_frozen.csv"));
  const auto time = frozen.column("time"), theta = frozen.column("theta"),
             error = frozen.column("error"), learned = frozen.column("learned");
  int checked = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (std::abs(time[i] - 2) > 1e-9 && std::abs(time[i] - 4) > 1e-9 &&
        std::abs(time[i] - 6) > 1e-9) {
      continue;
    }
    ++checked;
    EXPECT_LT(std::abs(error[i]), 5e-4) << time[i];
    EXPECT_NEAR(learned[i], 4.905 * std::sin(theta[i]), 0.04) << time[i];
  }
  EXPECT_EQ(checked, 3);
  const auto more = rows(file("ff_more.csv"));
  ASSERT_EQ(more.size(), 5u);
  EXPECT_NEAR(std::stod(more.front()[3]), 0.00023, 1e-5);
  EXPECT_NEAR(std::stod(more.back()[3]), 0.00017, 1e-5);
  EXPECT_LT(std::stod(more.front()[3]), std::stod(rows(file("ff_summary.csv")).back()[3]));
}

}  // namespace
}  // namespace dyson::examples
