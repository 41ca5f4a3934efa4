// The golden-file harness: every tests/compiler/golden/*.dnd carries its own expectations.
//   // CHECK: text          a line of the generated C++ contains `text` (in order, as FileCheck)
//   // expect error: L:C: message     (or `file:L:C: message` for a diagnostic in another file;
//   // expect warning: ...  / expect note: ...)   every error and warning must be expected;
//                                    notes are checked when listed
// A file name starts with `fail_` exactly when its compile must fail.
// DYSON_UPDATE_GOLDEN=1 rewrites the expectations from the compiler's current output
// (tests/compiler/update_golden.sh); review the diff like code.
#include "compiler/driver/compilation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::Compilation;
using dyson::compiler::Diagnostic;
using dyson::compiler::Severity;

const char* kCheck = "// CHECK: ";
const char* kExpect = "// expect ";

std::string severity_word(Severity s) {
  return s == Severity::error ? "error" : s == Severity::warning ? "warning" : "note";
}

// "error: 12:5: message" for the test file itself, "error: other.dnd:3:1: message" otherwise.
std::string expectation(const Diagnostic& d, const std::string& self) {
  std::string where = d.location.valid() ? d.location.to_string() : "";
  if (d.location.valid() && d.location.file->display_name() == self) {
    where = std::to_string(d.location.line) + ":" + std::to_string(d.location.column);
  }
  return severity_word(d.severity) + ": " + where + ": " + d.message;
}

struct Outcome {
  bool failed = false;
  std::string cpp;  // empty for a file without a system
  // Formatted while the compilation (which owns the source files) is alive.
  std::vector<std::pair<Severity, std::string>> diagnostics;
};

Outcome compile(const std::string& display_path) {
  Compilation c({dyson::compiler::default_library_path(), ""});
  Outcome out;
  if (c.load(display_path) && c.check()) {
    bool has_system = false;
    for (const auto& m : c.program().modules) {
      has_system |= m->is_system && m->location.file->display_name() == display_path;
    }
    if (has_system) {
      if (auto network = c.network()) out.cpp = c.emit(*network);
    }
  }
  out.failed = c.diagnostics().has_errors();
  for (const auto& d : c.diagnostics().all()) {
    out.diagnostics.emplace_back(d.severity, expectation(d, display_path));
  }
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// The generated lines worth pinning: the bodies of the functions that carry the network's meaning,
// and what the network asks of its plant (the description and its measured sensors).
std::vector<std::string> checkable_lines(const std::string& cpp) {
  std::vector<std::string> out;
  bool inside = false;
  bool in_measurements = false;
  const bool has_plant = cpp.find("kPlant{") != std::string::npos;
  for (const auto& line : lines_of(cpp)) {
    if (line.rfind("constexpr dyson::runtime::PlantDescription", 0) == 0) out.push_back(line);
    if (line.rfind("constexpr dyson::runtime::plant::MeasurementRequest", 0) == 0)
      in_measurements = true;
    if (in_measurements) {
      out.push_back(trim(line));
      in_measurements = line != "};";
      continue;
    }
    const bool function = line.rfind("void ", 0) == 0 || line.rfind("bool ", 0) == 0;
    if (function && (line.find("::evaluate(") != std::string::npos ||
                     line.find("::derivatives(") != std::string::npos ||
                     line.find("::zero_crossings(") != std::string::npos ||
                     line.find("::set_crossing_directions(") != std::string::npos ||
                     line.find("::crossing_time_rates(") != std::string::npos ||
                     line.find("::initial_state(") != std::string::npos ||
                     (has_plant && line.find("::initial_plant_state(") != std::string::npos) ||
                     line.find("::bind_parameters(") != std::string::npos ||
                     line.find("::reset(") != std::string::npos ||
                     line.find("::update(") != std::string::npos)) {
      inside = true;
      out.push_back(trim(line.substr(0, line.find('('))));
      continue;
    }
    if (inside && line == "}") inside = false;
    if (inside && line.find("static_cast<void>") == std::string::npos) out.push_back(trim(line));
  }
  return out;
}

class GoldenTest : public testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, MatchesItsExpectations) {
  fs::current_path(DYSON_SOURCE_DIR);
  const std::string path = GetParam();
  const std::string name = fs::path(path).filename().string();
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::vector<std::string> source = lines_of(buffer.str());
  const Outcome outcome = compile(path);

  if (const char* update = std::getenv("DYSON_UPDATE_GOLDEN"); update && *update == '1') {
    std::ofstream out(path, std::ios::trunc);
    std::vector<std::string> kept;
    for (const auto& line : source) {
      if (line.rfind(kCheck, 0) != 0 && line.rfind(kExpect, 0) != 0) kept.push_back(line);
    }
    while (!kept.empty() && trim(kept.back()).empty()) kept.pop_back();
    for (const auto& line : kept) out << line << "\n";
    out << "\n";
    for (const auto& d : outcome.diagnostics) out << kExpect << d.second << "\n";
    for (const auto& line : checkable_lines(outcome.cpp)) {
      if (!line.empty()) out << kCheck << line << "\n";
    }
    GTEST_SKIP() << "updated " << path;
  }

  std::vector<std::string> checks, expected;
  for (const auto& line : source) {
    if (line.rfind(kCheck, 0) == 0) checks.push_back(line.substr(std::strlen(kCheck)));
    if (line.rfind(kExpect, 0) == 0) expected.push_back(line.substr(std::strlen(kExpect)));
  }
  const bool must_fail = name.rfind("fail_", 0) == 0;
  EXPECT_EQ(outcome.failed, must_fail)
      << path
      << (must_fail ? " compiled, but its name says it must fail"
                    : " failed, but its name does not start with fail_");
  if (must_fail) {
    EXPECT_FALSE(expected.empty()) << path << " must say which error it expects";
  }

  // Diagnostics: the listed ones in order; every error and warning must be listed.
  std::vector<std::string> actual;
  for (const auto& [severity, text] : outcome.diagnostics) {
    const bool listed = std::find(expected.begin(), expected.end(), text) != expected.end();
    if (severity != Severity::note || listed) actual.push_back(text);
  }
  EXPECT_EQ(actual, expected) << "diagnostics of " << path;

  // CHECK lines: in order, each a substring of a later generated line than the one before.
  const auto generated = lines_of(outcome.cpp);
  std::size_t next = 0;
  for (const auto& check : checks) {
    bool found = false;
    for (; next < generated.size() && !found; ++next) {
      found = generated[next].find(check) != std::string::npos;
    }
    EXPECT_TRUE(found) << path << ": CHECK not found (in order): " << check
                       << "\n--- generated ---\n"
                       << outcome.cpp;
    if (!found) break;
  }
}

std::vector<std::string> golden_files() {
  std::vector<std::string> files;
  const fs::path dir = fs::path(DYSON_SOURCE_DIR) / "tests/compiler/golden";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".dnd") {
      files.push_back(fs::relative(entry.path(), DYSON_SOURCE_DIR).string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string test_name(const testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenTest, testing::ValuesIn(golden_files()), test_name);

}  // namespace
