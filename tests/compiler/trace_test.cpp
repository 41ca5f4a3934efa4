// The compiler against simulated traces: DND programs run through `dyson run`, and their traces
// are checked against analytic answers, not against the implementation.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Trace read_csv(const fs::path& path) {
  Trace t;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.columns.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    const char* p = line.data();
    const char* end = p + line.size();
    while (p < end) {
      double v = 0;
      const auto r = std::from_chars(p, end, v);
      EXPECT_EQ(r.ec, std::errc()) << line;
      row.push_back(v);
      p = r.ptr + 1;
    }
    t.rows.push_back(row);
  }
  return t;
}

// Runs `dyson run FILE OPTIONS --trace OUT` from the source folder; returns the trace.
Trace run(const std::string& file, const std::string& options, const std::string& name) {
  const fs::path out = fs::path(DYSON_TEST_WORK_DIR) / (name + ".csv");
  fs::create_directories(out.parent_path());
  std::string command = "cd '";
  command.append(DYSON_SOURCE_DIR).append("' && DYSON_CACHE_DIR='").append(DYSON_TEST_CACHE_DIR);
  command.append("' '").append(DYSON_EXECUTABLE).append("' run ").append(file).append(" ");
  command.append(options).append(" --quiet --trace '").append(out.string()).append("'");
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return read_csv(out);
}

// Two integrators in a loop give cos(omega t) to RK4 accuracy, and the energy is conserved.
TEST(Trace, HarmonicOscillatorFollowsCosine) {
  const Trace t = run("tests/compiler/trace/harmonic_oscillator.dnd",
                      "--until 10 --dt 0.001 --set omega=3 --set x0=0.5", "oscillator");
  ASSERT_EQ(t.rows.size(), 10001u);
  const auto time = t.column("time"), x = t.column("x"), v = t.column("v");
  const auto energy = t.column("energy");
  const double e0 = 0.5 * 9.0 * 0.25;
  for (const auto& row : t.rows) {
    ASSERT_NEAR(row[x], 0.5 * std::cos(3.0 * row[time]), 1e-9) << "t = " << row[time];
    ASSERT_NEAR(row[v], -1.5 * std::sin(3.0 * row[time]), 3e-9) << "t = " << row[time];
    ASSERT_NEAR(row[energy] / e0, 1.0, 1e-9) << "t = " << row[time];
  }
}

}  // namespace
