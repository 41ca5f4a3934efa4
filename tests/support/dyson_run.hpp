// Test support shared by the end-to-end tests: run `dyson run` as a user would, from the source
// folder with a private simulator cache, and read the CSV trace it writes. Header-only; the
// including target defines DYSON_EXECUTABLE, DYSON_SOURCE_DIR, DYSON_TEST_WORK_DIR and
// DYSON_TEST_CACHE_DIR.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace dyson::test_support {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Running dyson

inline std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The shortest text that reads back as exactly `value`.
inline std::string number_text(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) throw std::runtime_error("cannot format a number");
  return std::string(buffer, end);
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct RunResult {
  int exit_code = -1;  // -1 when dyson did not exit normally
  std::string stderr_text;
};

// A fresh folder per test under the build tree, for traces and private caches; kept when the
// test fails, so that its traces can be inspected.
class WorkDirectory {
 public:
  WorkDirectory() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(DYSON_TEST_WORK_DIR) / (std::string(test->test_suite_name()) + "_" +
                                             test->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~WorkDirectory() {
    if (!::testing::Test::HasFailure()) fs::remove_all(path_);
  }
  WorkDirectory(const WorkDirectory&) = delete;
  WorkDirectory& operator=(const WorkDirectory&) = delete;

  fs::path file(const std::string& name) const { return path_ / name; }

  // Runs `dyson run FILE ARGS...` from the source folder, as a user would, with DYSON_CACHE_DIR
  // set to `cache_dir` (the tests' shared cache unless given).
  RunResult run(const std::string& dnd_file, const std::vector<std::string>& args,
                const fs::path& cache_dir = DYSON_TEST_CACHE_DIR) {
    const fs::path stderr_file = file("stderr_" + std::to_string(runs_++) + ".txt");
    // Appended piece by piece: `"literal" + std::string&&` trips GCC 12's false -Wrestrict.
    std::string command = "cd ";
    command += shell_quote(DYSON_SOURCE_DIR);
    command += " && DYSON_CACHE_DIR=";
    command += shell_quote(cache_dir.string());
    command += " ";
    command += shell_quote(DYSON_EXECUTABLE);
    command += " run ";
    command += shell_quote(dnd_file);
    for (const auto& arg : args) {
      command += " ";
      command += shell_quote(arg);
    }
    command += " >/dev/null 2>";
    command += shell_quote(stderr_file.string());
    const int status = std::system(command.c_str());
    RunResult result;
    if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    result.stderr_text = read_text(stderr_file);
    return result;
  }

 private:
  fs::path path_;
  int runs_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Reading the trace

// A CSV trace: a header of column names, then one row of doubles per logged time.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  std::vector<double> column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] != name) continue;
      std::vector<double> values;
      values.reserve(rows.size());
      for (const auto& row : rows) values.push_back(row[c]);
      return values;
    }
    throw std::runtime_error("the trace has no column '" + name + "'");
  }
};

inline std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

inline Trace read_trace(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the trace " + path.string());
  Trace trace;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("empty trace " + path.string());
  trace.columns = split_commas(line);
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    const auto fields = split_commas(line);
    if (fields.size() != trace.columns.size()) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_number) +
                               ": wrong number of fields");
    }
    std::vector<double> row;
    for (const auto& field : fields) {
      double value = 0.0;
      const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (ec != std::errc() || end != field.data() + field.size()) {
        throw std::runtime_error(path.string() + ":" + std::to_string(line_number) +
                                 ": not a number: '" + field + "'");
      }
      row.push_back(value);
    }
    trace.rows.push_back(std::move(row));
  }
  return trace;
}

}  // namespace dyson::test_support
