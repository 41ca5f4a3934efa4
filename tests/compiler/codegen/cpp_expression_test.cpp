// How CppExpression prints trees too deep for g++: parts that are always evaluated become
// volatile temporaries, parts under an operand that `if`, `and` or `or` may skip become lambdas
// called in their place, so that they are still evaluated only when the DND says (issue 12,
// class 1). The million-term chains without a branch are in long_chains_test.cpp.
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/simulator_build.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string repeated(const std::string& piece, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += piece;
  return out;
}

std::string emit(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "cpp_expression";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  std::string cpp;
  if (c.load(path) && c.check()) {
    if (auto network = c.network()) cpp = c.emit(*network);
  }
  EXPECT_FALSE(c.diagnostics().has_errors());
  return cpp;
}

std::string run(const fs::path& simulator, const std::string& arguments) {
  const std::string command = simulator.string() + " " + arguments + " 2>&1";
  std::string printed;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) printed += buffer;
    EXPECT_EQ(pclose(pipe), 0) << printed;
  }
  return printed;
}

// 10,000 terms (50 parts) under `then` and right of `or` (DND brackets `and` inside `or`): g++
// compiles them, they keep their values, and the emitted C++ calls the cut-out parts only inside
// the branch that may skip them.
constexpr int kTerms = 10000;

const std::string kBranches =
    "system S(a: real = 1) {\n"
    "  output x: real = if a > 0 then a" +
    repeated(" + a", kTerms - 1) +
    " else 0;\n"
    "  output y: bool = a < 0 or (a > 0" +
    repeated(" and a > 0", kTerms - 1) + ");\n}\n";

TEST(CppExpression, DeepSkippableOperandsBecomeLambdasCalledInTheirBranch) {
  const std::string cpp = emit("branches_emit.dnd", kBranches);
  // Defined first, evaluated only where called: inside ?: and right of ||.
  EXPECT_NE(cpp.find("const auto f0 = [&] { const volatile auto v = a + a + a"), std::string::npos);
  EXPECT_NE(cpp.find("? f"), std::string::npos);
  EXPECT_NE(cpp.find("|| (f"), std::string::npos);
  // No always-evaluated temporary holds a part of a branch.
  EXPECT_EQ(cpp.find("const volatile auto t"), std::string::npos);
}

TEST(CppExpression, DeepSkippableOperandsBuildAndKeepTheirValues) {
  const std::string cpp = emit("branches_build.dnd", kBranches);
  ASSERT_FALSE(cpp.empty());
  ASSERT_EQ(setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1), 0);
  const auto build = dyson::compiler::build_simulator(cpp, "S");
  double sum = 0.1;  // left to right, as the DND reads
  for (int i = 1; i < kTerms; ++i) sum += 0.1;
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, sum).ptr;
  const std::string positive = run(build.executable, "--until 0.001 --set a=0.1");
  EXPECT_NE(positive.find("x = " + std::string(text, end)), std::string::npos) << positive;
  EXPECT_NE(positive.find("y = 1"), std::string::npos) << positive;
  const std::string negative = run(build.executable, "--until 0.001 --set a=-0.1");
  EXPECT_NE(negative.find("x = 0\n"), std::string::npos) << negative;
  EXPECT_NE(negative.find("y = 1"), std::string::npos) << negative;
}

}  // namespace
