// examples/iteration_axis.gnuplot, the x axis of the training scripts' iteration-duration plots:
// drawn by gnuplot (to SVG, whose tic labels are text), its tics are whole iterations, each one
// for a few iterations and a whole step for many, where gnuplot alone labels 1, 1.5, 2, 2.5, 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/dyson_run.hpp"

namespace dyson::examples {
namespace {

using test_support::read_text;
using test_support::shell_quote;
using test_support::WorkDirectory;

const std::string kAxis = std::string(DYSON_SOURCE_DIR) + "/examples/iteration_axis.gnuplot";

// The x tic labels of a duration plot of `iterations` iterations, with or without the axis
// script. The plot has no y tics, key or titles, so that every text of the SVG is an x tic.
std::vector<std::string> x_tics(const WorkDirectory& work, int iterations, bool with_axis) {
  const std::string name = "n" + std::to_string(iterations) + (with_axis ? "_axis" : "");
  const auto csv = work.file(name + ".csv");
  {
    std::ofstream out(csv);
    out << "iteration,duration,end\n";
    for (int k = 1; k <= iterations; ++k) out << k << "," << 2.5 * k << ",failed\n";
  }
  const auto script = work.file(name + ".gnuplot");
  const auto svg = work.file(name + ".svg");
  {
    std::ofstream out(script);
    out << "set terminal svg size 900,500 noenhanced\n"
        << "set output '" << svg.string() << "'\n"
        << "set datafile separator ','\n"
        << "unset ytics\nunset key\n";
    if (with_axis) out << "call '" << kAxis << "' '" << csv.string() << "'\n";
    out << "plot '" << csv.string() << "' using 1:2 with linespoints\n";
  }
  const std::string command = "gnuplot " + shell_quote(script.string());
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  const std::string picture = read_text(svg);
  std::vector<std::string> labels;
  const std::regex text("<text>\\s*([^<]*?)\\s*</text>");
  for (auto it = std::sregex_iterator(picture.begin(), picture.end(), text);
       it != std::sregex_iterator(); ++it) {
    labels.push_back((*it)[1].str());
  }
  return labels;
}

TEST(IterationAxis, TicsAreWholeIterations) {
  WorkDirectory work;
  // The defect it mends, so that this test can see it: gnuplot's own tics for three iterations.
  const auto plain = x_tics(work, 3, false);
  EXPECT_NE(std::find(plain.begin(), plain.end(), "1.5"), plain.end())
      << ::testing::PrintToString(plain);

  EXPECT_EQ(x_tics(work, 1, true), std::vector<std::string>{"1"});
  EXPECT_EQ(x_tics(work, 3, true), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(x_tics(work, 10, true).size(), 10u);
  // 100 iterations (the cart-pole's limit): every tenth, whole numbers all.
  EXPECT_EQ(x_tics(work, 100, true), (std::vector<std::string>{"10", "20", "30", "40", "50", "60",
                                                               "70", "80", "90", "100"}));
  for (const int n : {7, 23, 37, 64}) {
    const auto labels = x_tics(work, n, true);
    EXPECT_GE(labels.size(), 3u) << n;
    for (const auto& label : labels) {
      EXPECT_TRUE(std::regex_match(label, std::regex("[0-9]+"))) << n << ": " << label;
    }
  }
}

// Every training script draws its duration plot on that axis.
TEST(IterationAxis, EachTrainingScriptUsesIt) {
  for (const char* example : {"hopper", "cartpole", "biped"}) {
    const std::string script =
        read_text(std::string(DYSON_SOURCE_DIR) + "/examples/" + example + "/train.sh");
    EXPECT_NE(script.find("call \"$root/examples/iteration_axis.gnuplot\""), std::string::npos)
        << example;
  }
}

}  // namespace
}  // namespace dyson::examples
