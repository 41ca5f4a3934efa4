// docs/running.md against the code: every option `dyson run --help` lists has a row there with
// the default the help shows, every row is an option, and the training summary's columns and
// every `end` value the runtime writes are documented, with the meaning a run shows.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/dyson_run.hpp"

namespace {

using dyson::test_support::read_text;
using dyson::test_support::shell_quote;
using dyson::test_support::WorkDirectory;

std::string running_md() {
  return read_text(std::string(DYSON_SOURCE_DIR) + "/docs/running.md");
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

// What `dyson run --help` prints.
std::string run_help() {
  const std::string command = shell_quote(DYSON_EXECUTABLE) + " run --help 2>&1";
  std::string printed;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return printed;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) printed += buffer;
  EXPECT_EQ(pclose(pipe), 0) << printed;
  return printed;
}

// The options of the help's option lines ("  --until SECONDS=10  Simulated time in seconds"),
// each with the default the help shows after its value's name ("" when it shows none: a flag,
// or a name such as NAME=VALUE, all capitals, that is no value). CLI11 starts every option line
// with spaces and a dash; descriptions that wrap start with more spaces and no dash.
std::map<std::string, std::string> help_options(const std::string& help) {
  std::map<std::string, std::string> options;
  const std::regex line_start(R"(^\s+(-[A-Za-z],)?(--[a-z][a-z0-9-]*)( [^ =]+=([^ ]+))?)");
  const std::regex value_name("[A-Z_]+");
  for (const std::string& line : lines_of(help)) {
    std::smatch m;
    if (!std::regex_search(line, m, line_start)) continue;
    const std::string shown = m[4].matched ? m[4].str() : "";
    options[m[2]] = std::regex_match(shown, value_name) ? "" : shown;
  }
  return options;
}

// The option rows of running.md's tables: "| `--until SECONDS` | 10 | ... |" gives --until and
// its default cell.
std::map<std::string, std::string> documented_options(const std::string& doc) {
  std::map<std::string, std::string> rows;
  const std::regex row(R"(^\| `(-[A-Za-z], )?(--[a-z][a-z0-9-]*)[^`]*` \|([^|]*)\|)");
  for (const std::string& line : lines_of(doc)) {
    std::smatch m;
    if (std::regex_search(line, m, row)) rows[m[2]] = m[3];
  }
  return rows;
}

// Every option of `dyson run` has a row in running.md whose default cell holds the default the
// help shows, and every row names an option that exists.
TEST(RunningDoc, EveryRunOptionHasARowWithItsDefault) {
  const auto help = help_options(run_help());
  // The run options, `dyson run`'s own (--system, --library-path) and --help: far more than a
  // few, so that a help text this test no longer reads cannot pass for an empty one.
  ASSERT_GE(help.size(), 30u) << run_help();
  ASSERT_EQ(help.count("--until"), 1u);
  const auto rows = documented_options(running_md());
  for (const auto& [option, default_value] : help) {
    const auto row = rows.find(option);
    ASSERT_TRUE(row != rows.end()) << option << " has no row in docs/running.md";
    if (!default_value.empty()) {
      EXPECT_NE(row->second.find("`" + default_value + "`"), std::string::npos)
          << option << ": the help's default is " << default_value << ", the row says "
          << row->second;
    }
  }
  for (const auto& [option, cell] : rows) {
    EXPECT_EQ(help.count(option), 1u)
        << "docs/running.md documents " << option << ", which `dyson run --help` does not list";
  }
}

// The `end` values the training run can write: the string literals of the statement that
// formats a summary row in runtime/training/training_run.cpp.
std::set<std::string> ends_in_the_code() {
  const std::string code =
      read_text(std::string(DYSON_SOURCE_DIR) + "/runtime/training/training_run.cpp");
  const std::size_t start = code.find("std::string row = fmt::format(");
  std::set<std::string> ends;
  if (start == std::string::npos) return ends;
  const std::string statement = code.substr(start, code.find(';', start) - start);
  const std::regex literal(R"re("([a-z_]+)")re");
  for (auto it = std::sregex_iterator(statement.begin(), statement.end(), literal);
       it != std::sregex_iterator(); ++it) {
    ends.insert((*it)[1]);
  }
  return ends;
}

// The rows of running.md's table of ends: "| `failed` | ... |".
std::set<std::string> documented_ends(const std::string& doc) {
  std::set<std::string> ends;
  const std::size_t start = doc.find("### The values of `end`");
  if (start == std::string::npos) return ends;
  const std::regex row(R"(^\| `([a-z_]+)` \|)");
  for (const std::string& line : lines_of(doc.substr(start))) {
    if (line.rfind("## ", 0) == 0) break;
    std::smatch m;
    if (std::regex_search(line, m, row)) ends.insert(m[1]);
  }
  return ends;
}

// running.md's table of ends lists exactly the values the runtime writes.
TEST(RunningDoc, EveryEndTheRuntimeWritesIsDocumented) {
  const auto code = ends_in_the_code();
  ASSERT_GE(code.size(), 3u) << "the summary row's statement was not found in training_run.cpp";
  EXPECT_EQ(documented_ends(running_md()), code);
}

// The summary's columns and ends mean what running.md says: three runs of one network end as
// failed (--fail-when became true, at t = 1), succeeded (--succeed-when, at t = 2) and
// time_limit (neither, at 0.5 s), each row `iteration,duration,end` and the --summary-signals'
// final values.
TEST(RunningDoc, TheSummaryHasTheDocumentedColumnsAndEnds) {
  const std::string doc = running_md();
  for (const char* column : {"`iteration`", "`duration`", "`end`", "`--summary-signals`"}) {
    EXPECT_NE(doc.find(column), std::string::npos) << column;
  }
  struct Case {
    std::vector<std::string> args;
    std::string row;
  };
  const std::vector<Case> cases{
      {{"--until", "5", "--fail-when", "up", "--succeed-when", "done"}, "1,1,failed,1"},
      {{"--until", "5", "--succeed-when", "done"}, "1,2,succeeded,2"},
      {{"--until", "5", "--iteration-time", "0.5", "--fail-when", "up"}, "1,0.5,time_limit,0.5"},
  };
  for (const Case& c : cases) {
    WorkDirectory work;
    const auto summary = work.file("summary.csv");
    auto args = c.args;
    args.insert(args.end(), {"--dt", "0.01", "--summary", summary.string(), "--summary-signals",
                             "level", "--quiet"});
    const auto run = work.run("tests/docs/ends.dnd", args);
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_EQ(read_text(summary), "iteration,duration,end,level\n" + c.row + "\n");
  }
}

}  // namespace
