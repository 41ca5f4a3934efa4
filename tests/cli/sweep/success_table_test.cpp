#include "cli/sweep/success_table.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

namespace dyson::cli::sweep {
namespace {

TEST(SweepSuccessTable, WilsonIntervalMatchesItsFormula) {
  // Reference values of the Wilson score interval at z = 1.96 (e.g. Newcombe 1998, table I:
  // 81/263 -> 0.2553-0.3662; 15/148 -> 0.0624-0.1605; 0/20 -> 0-0.1611; 29/32 worked by hand).
  const auto check = [](std::size_t k, std::size_t n, double low, double high) {
    const Interval i = wilson_interval(k, n);
    EXPECT_NEAR(i.low, low, 5e-5) << k << "/" << n;
    EXPECT_NEAR(i.high, high, 5e-5) << k << "/" << n;
  };
  check(81, 263, 0.2553, 0.3662);
  check(15, 148, 0.0624, 0.1605);
  check(0, 20, 0.0, 0.1611);
  check(20, 20, 0.8389, 1.0);
  check(29, 32, 0.7578, 0.9676);
  EXPECT_EQ(wilson_interval(0, 0).low, 0.0);
  EXPECT_EQ(wilson_interval(0, 0).high, 1.0);
}

CellResult cell(std::size_t number, std::vector<std::string> values,
                std::optional<std::int64_t> first, std::string status = "ok") {
  CellResult r;
  r.cell = number;
  r.values = std::move(values);
  r.first_success = first;
  r.status = std::move(status);
  r.iterations = 10;
  r.simulated_seconds = 10.0 * static_cast<double>(number);  // cell N's iterations last N s
  return r;
}

TEST(SweepSuccessTable, RowsPerValueOfTheGridsThatAreNotReplicates) {
  const std::vector<Grid> grids{{"k1", {"0.15", "0.17"}}, {"seed", {"1", "2", "3"}}};
  // In completion order, not cell order.
  const std::vector<CellResult> results{cell(5, {"0.17", "2"}, 4),
                                        cell(1, {"0.15", "1"}, std::nullopt),
                                        cell(4, {"0.17", "1"}, 9),
                                        cell(2, {"0.15", "2"}, 12),
                                        cell(6, {"0.17", "3"}, std::nullopt, "error"),
                                        cell(3, {"0.15", "3"}, std::nullopt)};
  const SuccessTable table = success_table(grids, {"seed"}, results);
  ASSERT_EQ(table.columns, std::vector<std::string>{"k1"});
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0].values, std::vector<std::string>{"0.15"});
  EXPECT_EQ(table.rows[0].cells, 3u);
  EXPECT_EQ(table.rows[0].learned, 1u);
  EXPECT_EQ(table.rows[0].median_first_success, 12.0);
  EXPECT_EQ(table.rows[1].learned, 2u);
  EXPECT_EQ(table.rows[1].failed_runs, 1u);
  EXPECT_EQ(table.rows[1].median_first_success, 6.5);
  EXPECT_NEAR(table.rows[1].interval.low, wilson_interval(2, 3).low, 1e-15);

  std::ostringstream text;
  print_table(table, text);
  EXPECT_EQ(text.str(),
            "k1    cells  learned  success  95% interval  median first  failed  mean iteration\n"
            "0.15  3      1        0.33     [0.06, 0.79]  12            0       2 s\n"
            "0.17  3      2        0.67     [0.21, 0.94]  6.5           1       5 s\n");
  EXPECT_DOUBLE_EQ(table.rows[1].mean_iteration_seconds, 5.0);  // cells 4, 5, 6

  // Every grid a replicate: one row over all cells.
  const SuccessTable all = success_table(grids, {"k1", "seed"}, results);
  ASSERT_EQ(all.rows.size(), 1u);
  EXPECT_EQ(all.rows[0].cells, 6u);
  EXPECT_EQ(all.rows[0].learned, 3u);
}

TEST(SweepSuccessTable, RowsFollowTheGridsOrderWhenAReplicateComesFirst) {
  const std::vector<Grid> grids{{"seed", {"1", "2"}}, {"k", {"0.3", "0.1", "0.2"}}};
  std::vector<CellResult> results;
  for (std::size_t n = 1; n <= 6; ++n) {
    results.push_back(cell(n, {n <= 3 ? "1" : "2", grids[1].values[(n - 1) % 3]}, 1));
  }
  const SuccessTable table = success_table(grids, {"seed"}, results);
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.rows[0].values[0], "0.3");
  EXPECT_EQ(table.rows[1].values[0], "0.1");
  EXPECT_EQ(table.rows[2].values[0], "0.2");
  EXPECT_EQ(table.rows[2].cells, 2u);
}

// table.png's axes, drawn to SVG (whose tic labels are text) from the script draw_table writes:
// a numeric grid's tics are its values as written, and the median first success, an iteration,
// has whole-number tics (gnuplot's own were 0.5, 1, 1.5, ... on both axes).
TEST(SweepSuccessTable, ThePicturesTicsAreTheGridsValuesAndWholeIterations) {
  const std::vector<Grid> grids{{"n_a", {"1", "2", "3"}}, {"seed", {"1", "2"}}};
  const std::vector<CellResult> results{cell(1, {"1", "1"}, 2), cell(2, {"1", "2"}, 2),
                                        cell(3, {"2", "1"}, 3), cell(4, {"2", "2"}, 4),
                                        cell(5, {"3", "1"}, 1), cell(6, {"3", "2"}, std::nullopt)};
  const SuccessTable table = success_table(grids, {"seed"}, results);
  ASSERT_EQ(table.rows.at(1).median_first_success, 3.5);
  const std::filesystem::path dir =
      std::filesystem::path(DYSON_TEST_WORK_DIR) / "success_table_tics";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_table_csv(table, dir / "table.csv");
  std::ostringstream errors;
  ASSERT_TRUE(draw_table(table, dir, errors)) << errors.str();
  EXPECT_TRUE(std::filesystem::exists(dir / "table.png"));

  std::ifstream in(dir / "table.gnuplot");
  std::string script((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  script = std::regex_replace(script, std::regex("set terminal pngcairo"), "set terminal svg");
  script = std::regex_replace(script, std::regex("'table\\.png'"), "'table.svg'");
  std::ofstream(dir / "svg.gnuplot") << script;
  const std::string command = "cd '" + dir.string() + "' && gnuplot svg.gnuplot";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream svg_file(dir / "table.svg");
  const std::string svg((std::istreambuf_iterator<char>(svg_file)),
                        std::istreambuf_iterator<char>());
  // gnuplot's SVG: each text in a group anchored "middle" (x tics, titles), "end" (y tics, the
  // key) or "start" (y2 tics).
  std::vector<std::string> x_tics, y2_tics;
  const std::regex text("text-anchor=\"(middle|start)\"[^>]*>\\s*<text>\\s*([^<]*?)\\s*</text>");
  const std::regex number("[0-9.]+");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator();
       ++it) {
    const std::string label = (*it)[2].str();
    if (!std::regex_match(label, number)) continue;  // a title
    ((*it)[1].str() == "middle" ? x_tics : y2_tics).push_back(label);
  }
  EXPECT_EQ(x_tics, (std::vector<std::string>{"1", "2", "3"}));
  ASSERT_GE(y2_tics.size(), 3u);
  for (const auto& label : y2_tics) {
    EXPECT_TRUE(std::regex_match(label, std::regex("[0-9]+"))) << label;
  }
}

}  // namespace
}  // namespace dyson::cli::sweep
