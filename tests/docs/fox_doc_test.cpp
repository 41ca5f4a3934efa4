// docs/fox.md's complete example is accepted by dyson as written there, and behaves as the page
// says: from zero weights it learns (the squared error per iteration falls well below the
// run without learning), and at too large a rate it does hardly better than no learning.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/support/dyson_run.hpp"

namespace {

using dyson::test_support::read_text;
using dyson::test_support::WorkDirectory;

// The code block after the heading "### A complete example" in docs/fox.md ("" if none).
std::string complete_example() {
  const std::string doc = read_text(std::string(DYSON_SOURCE_DIR) + "/docs/fox.md");
  const std::size_t heading = doc.find("### A complete example");
  if (heading == std::string::npos) return "";
  const std::size_t open = doc.find("```\n", heading);
  if (open == std::string::npos) return "";
  const std::size_t close = doc.find("```\n", open + 4);
  return close == std::string::npos ? "" : doc.substr(open + 4, close - open - 4);
}

// The `miss` column of a summary CSV (header iteration,duration,end,miss).
std::vector<double> misses(const std::string& summary) {
  std::vector<double> values;
  std::stringstream lines(summary);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "iteration,duration,end,miss");
  while (std::getline(lines, line)) values.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  return values;
}

// The example's training run as the page gives it, with `extra` options; its misses.
std::vector<double> train(WorkDirectory& work, const std::string& name,
                          const std::vector<std::string>& extra) {
  const auto summary = work.file(name + ".csv");
  std::vector<std::string> args{
      "--dt",      "0.01",           "--iterations",      "10",   "--iteration-time", "8",
      "--summary", summary.string(), "--summary-signals", "miss", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = work.run(work.file("track.dnd").string(), args);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return misses(read_text(summary));
}

TEST(FoxDoc, TheCompleteExampleLearns) {
  const std::string example = complete_example();
  ASSERT_NE(example.find("system Track"), std::string::npos) << "no example found in docs/fox.md";
  WorkDirectory work;
  std::ofstream(work.file("track.dnd")) << example;

  // Without learning the output stays 0: the reference's 0.5^2 over 8 s, every iteration.
  const auto ablation = train(work, "ablation", {"--no-learning"});
  ASSERT_EQ(ablation.size(), 10u);
  for (double miss : ablation) EXPECT_NEAR(miss, 2.0, 1e-9);

  const auto learning = train(work, "learning", {});
  ASSERT_EQ(learning.size(), 10u);
  EXPECT_LT(learning.back(), 0.5 * learning.front());
  EXPECT_LT(learning.back(), 0.2 * ablation.back());

  const auto too_fast = train(work, "too_fast", {"--set", "rate=200"});
  ASSERT_EQ(too_fast.size(), 10u);
  EXPECT_GT(too_fast.back(), 0.5 * ablation.back());
  EXPECT_GT(too_fast.back(), 3 * learning.back());
}

}  // namespace
