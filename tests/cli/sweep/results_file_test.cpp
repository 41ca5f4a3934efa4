#include "cli/sweep/results_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/dyson_run.hpp"

namespace dyson::cli::sweep {
namespace {

using test_support::read_text;
using test_support::WorkDirectory;

ResultsLayout layout() {
  return {{"learn.seed", "k"}, {"laps", "k1"}};
}

CellResult result(std::size_t cell) {
  CellResult r;
  r.cell = cell;
  r.values = {std::to_string(cell), "0.5"};
  r.status = "ok";
  r.iterations = 7;
  r.first_success = 7;
  r.falls = 6;
  r.simulated_seconds = 280.479;
  r.wall_seconds = 2.5;
  r.final_values = {"3", "0.17"};
  return r;
}

TEST(SweepResultsFile, RowsRoundTripWithQuotedMessages) {
  CellResult r = result(3);
  r.status = "error";
  r.exit_status = 1;
  r.first_success.reset();
  r.message = "error: state \"x\" is NaN at t = 1.5 s, 2nd line";
  const std::string row = layout().row(r);
  EXPECT_EQ(row,
            "3,3,0.5,error,1,7,,6,280.479,2.500,3,0.17,\"error: state \"\"x\"\" is NaN at t = "
            "1.5 s, 2nd line\"\n");
  EXPECT_EQ(layout().parse_row(row.substr(0, row.size() - 1)), r);
  // A message's line breaks become "; ", so that a row stays one line.
  r.message = "first\nsecond";
  const std::string two_lines = layout().row(r);
  EXPECT_EQ(two_lines.find('\n'), two_lines.size() - 1);
  EXPECT_EQ(layout().parse_row(two_lines.substr(0, two_lines.size() - 1)).message, "first; second");
}

TEST(SweepResultsFile, RefusesMalformedRows) {
  for (const char* line :
       {"", "1,2", "x,1,0.5,ok,0,7,7,6,1,2,3,0.17,", "1,1,0.5,maybe,0,7,7,6,1,2,3,0.17,",
        "1,1,0.5,ok,0,7,7,6,1,2,3,0.17,\"", "1,1,0.5,ok,0,7,7,6,nan,2,3,0.17,"}) {
    EXPECT_THROW(layout().parse_row(line), ResultsError) << line;
  }
}

TEST(SweepResultsFile, AppendsAndResumesPastARowCutShort) {
  WorkDirectory work;
  const auto path = work.file("sweep.csv");
  {
    ResultsFile file(path, layout(), false);
    file.append(result(2));
    file.append(result(1));
  }
  EXPECT_THROW(ResultsFile(path, layout(), false), ResultsError);  // never overwrites
  // A kill in mid-write leaves a row without its newline: not a result.
  std::ofstream(path, std::ios::app) << "3,3,0.5,ok,0,7";
  auto rows = read_results(path, layout());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], result(2));
  {
    ResultsFile file(path, layout(), true);
    file.append(result(3));
    rows = read_results(path, layout());
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[2], result(3));
    file.rewrite_sorted(rows);
  }
  EXPECT_EQ(read_text(path), layout().header() + layout().row(result(1)) + layout().row(result(2)) +
                                 layout().row(result(3)));
}

TEST(SweepResultsFile, RefusesAHeaderCutShortAndAppendsAfterTheRewrite) {
  WorkDirectory work;
  const auto path = work.file("sweep.csv");
  std::ofstream(path) << "cell,learn.se";  // a full disk while the sweep began
  try {
    read_results(path, layout());
    FAIL();
  } catch (const ResultsError& e) {
    EXPECT_NE(std::string(e.what()).find("no header (the file is empty or cut short)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
  ResultsFile file(path, layout(), false);
  file.append(result(1));
  file.rewrite_sorted({result(1)});
  // The descriptor open for appending is the replaced file's: a row sent there would be lost.
  EXPECT_THROW(file.append(result(2)), ResultsError);
  EXPECT_EQ(read_results(path, layout()).size(), 1u);
}

TEST(SweepResultsFile, RefusesAnotherSweepsFile) {
  WorkDirectory work;
  const auto path = work.file("sweep.csv");
  { ResultsFile file(path, layout(), false); }
  const ResultsLayout other{{"learn.seed"}, {}};
  try {
    read_results(path, other);
    FAIL();
  } catch (const ResultsError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.csv:1: error: the header is not this sweep's"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(path, std::ios::app) << "1,1,0.5,ok,0,7,7,6,1,2,3\n";
  try {
    read_results(path, layout());
    FAIL();
  } catch (const ResultsError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.csv:2: error: expected 13 fields, found 11"),
              std::string::npos)
        << e.what();
  }
}

TEST(SweepResultsFile, CsvFields) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(split_csv("a,\"b,c\",,\"d\"\"e\""), (std::vector<std::string>{"a", "b,c", "", "d\"e"}));
  EXPECT_FALSE(split_csv("a,\"b"));
}

}  // namespace
}  // namespace dyson::cli::sweep
