// A DND signal may be named after any macro the generated code's includes define: the C++
// compiler that builds simulators lists them at build time (compiler/codegen/macro_names.cmake)
// and CppNames renames such signals. A hand-written list missed `CLOCKS_PER_SEC` and `EINVAL`,
// and the simulator did not compile (issue 12, class 5).
#include "compiler/generated_code_macros.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/simulator_build.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::codegen::kGeneratedCodeMacros;

// DND spells a name as a letter, then letters and digits with single '_' between them, and
// keeps its keywords to itself.
bool dnd_can_name_a_signal(std::string_view name) {
  static const std::set<std::string_view> keywords{
      "module", "system", "input", "output",  "signal", "instance", "plant",
      "import", "if",     "then",  "else",    "and",    "or",       "not",
      "true",   "false",  "fox",   "machine", "const"};
  if (keywords.count(name) || name.empty() || name.back() == '_') return false;
  const auto letter_or_digit = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  };
  if (!(name[0] >= 'a' && name[0] <= 'z') && !(name[0] >= 'A' && name[0] <= 'Z')) return false;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (name[i] == '_' ? name[i - 1] == '_' : !letter_or_digit(name[i])) return false;
  }
  return true;
}

TEST(GeneratedCodeMacros, ListHoldsTheCLibrarysMacros) {
  const std::set<std::string_view> macros(kGeneratedCodeMacros.begin(), kGeneratedCodeMacros.end());
  for (const char* name :
       {"errno", "EOF", "NAN", "M_PI", "INT_MAX", "stdout", "CLOCKS_PER_SEC", "EINVAL", "stdin"}) {
    EXPECT_TRUE(macros.count(name)) << name;
  }
}

TEST(GeneratedCodeMacros, SignalsNamedAfterEveryMacroBuildAndRun) {
  std::string text = "system S(a: real = 1) {\n";
  int count = 0;
  std::string last;
  for (const auto macro : kGeneratedCodeMacros) {
    if (!dnd_can_name_a_signal(macro)) continue;
    last = std::string(macro);
    text += "  output " + last + ": real = a + " + std::to_string(count++) + ";\n";
  }
  text += "}\n";
  ASSERT_GT(count, 500);
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "macros";
  fs::create_directories(dir);
  std::ofstream(dir / "macros.dnd") << text;
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  ASSERT_TRUE(c.load(dir / "macros.dnd") && c.check());
  const auto network = c.network();
  ASSERT_TRUE(network);
  ASSERT_EQ(setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1), 0);
  const auto build = dyson::compiler::build_simulator(c.emit(*network), "S");
  const std::string command = build.executable.string() + " --until 0.001 --set a=0.5 2>&1";
  std::string printed;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) printed += buffer;
    EXPECT_EQ(pclose(pipe), 0) << printed.substr(0, 2000);
  }
  // The last one, and `errno`, under their own names with their own values.
  EXPECT_NE(printed.find(last + " = " + std::to_string(count - 1) + ".5"), std::string::npos)
      << printed.substr(0, 2000);
  EXPECT_NE(printed.find("\n  errno = "), std::string::npos) << printed.substr(0, 2000);
}

}  // namespace
