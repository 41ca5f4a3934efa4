// Long flat input through every pass after the parser: a million-term chain of `+`, `*`, `and`
// and `^` is a tree a million levels deep, and a hundred thousand signals in a chain are a
// schedule a hundred thousand deep; lowering, elaboration, scheduling, both code generators,
// the IR printer and the destructors must handle both without recursion (issue 12, class 1).
// Everything runs on a 2 MiB stack, a quarter of the usual 8 MiB.
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/simulator_build.hpp"
#include "compiler/toolchain_paths.hpp"
#include "tests/compiler/small_stack.hpp"
#include "tests/support/sanitizer_build.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::Compilation;
using dyson::compiler::testing::on_small_stack;

using dyson::compiler::testing::kSmallStack;

std::string repeated(const std::string& piece, int n) {
  std::string out;
  out.reserve(piece.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out += piece;
  return out;
}

struct Output {
  std::string first_error;  // empty when check, emit and graph all succeeded
  std::string cpp;
  std::string dot;
  std::string source_dot;  // `dyson graph`'s diagram as written, every level drawn
};

// Loads, checks (which emits too), elaborates, emits C++ and the graph; everything, the
// compilation's destruction included, on a small stack.
Output compile_on_small_stack(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "long_chains";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  Output out;
  on_small_stack(kSmallStack, [&] {
    Compilation c({dyson::compiler::default_library_path(), ""});
    if (c.load(path) && c.check()) {
      if (auto network = c.network()) {
        out.cpp = c.emit(*network);
        out.dot = c.emit_graph(*network);
        out.source_dot = c.source_graph("", {-1}, {}).value_or("");
      }
    }
    const auto& all = c.diagnostics().all();
    if (!all.empty()) out.first_error = dyson::compiler::format_diagnostic(all.front());
    if (out.cpp.empty() && out.first_error.empty()) out.first_error = "no code";
  });
  return out;
}

std::string system_with(const std::string& expression, const std::string& type = "real") {
  return "system S(a: real = 1) {\n  output x: " + type + " = " + expression + ";\n}\n";
}

// A million terms of each chain check and emit; the C++ keeps the chain's left-to-right
// grouping without parentheses (and `^`, which groups from the right, as nested calls), cut
// into temporaries a few hundred levels deep so that g++ can compile it. Under the sanitizers
// 200,000 terms (a minute there otherwise): as far past what recursion on the small stack
// survives, whose frames the sanitizers make larger still.
TEST(LongChains, MillionTermChainsCheckAndEmit) {
  const int n = dyson::test_support::kSanitizerBuild ? 200000 : 1000000;
  struct Chain {
    const char* name;
    std::string text;
    std::string emitted_start;
  };
  const std::vector<Chain> chains{
      {"sum", system_with("a" + repeated(" + a", n - 1)), "t0 = a + a + a + a"},
      {"product", system_with("a" + repeated(" * a", n - 1)), "t0 = a * a * a * a"},
      {"and", system_with("a > 0" + repeated(" and a > 0", n - 1), "bool"),
       "t0 = a > 0.0 && a > 0.0 && a > 0.0"},
      {"power", system_with("a" + repeated(" ^ a", n - 1)), "t0 = std::pow(a, std::pow(a, "},
  };
  for (const auto& chain : chains) {
    const Output out = compile_on_small_stack(std::string(chain.name) + ".dnd", chain.text);
    EXPECT_EQ(out.first_error, "") << chain.name;
    EXPECT_NE(out.cpp.find("x = [&] { const volatile auto " + chain.emitted_start),
              std::string::npos)
        << chain.name;
    EXPECT_NE(out.cpp.find("t" + std::to_string(n / 250) + " = "), std::string::npos) << chain.name;
    EXPECT_GT(out.cpp.size(), static_cast<std::size_t>(n) * 4) << chain.name;
    EXPECT_NE(out.dot.find("digraph"), std::string::npos) << chain.name;
    EXPECT_NE(out.source_dot.find("digraph"), std::string::npos) << chain.name;
  }
}

// g++ compiles the C++ of a 100,000-term sum, and the simulator adds left to right as the
// DND reads: 0.1 added 100,000 times in that order is 10000.000000018848, not 10000.
// The Sanitize build compiles simulators with -fsanitize=undefined, whose checks on each of the
// sum's member reads make g++'s time grow quadratically (10,000 terms 23 s, 20,000 terms 104 s,
// so 100,000 terms about 40 min): there the sum has 10,000 terms, still cut into temporaries,
// and 0.1 added 10,000 times left to right is 1000.0000000001588.
TEST(LongChains, HundredThousandTermSumBuildsAndAddsLeftToRight) {
  constexpr bool sanitized_simulators = !dyson::compiler::kSanitizerFlags.empty();
  const int n = sanitized_simulators ? 10000 : 100000;
  const std::string expected =
      sanitized_simulators ? "x = 1000.0000000001588" : "x = 10000.000000018848";
  const Output out =
      compile_on_small_stack("sum_build.dnd", system_with("a" + repeated(" + a", n - 1)));
  ASSERT_EQ(out.first_error, "");
  ASSERT_EQ(setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1), 0);
  const auto build = dyson::compiler::build_simulator(out.cpp, "S");
  const std::string command = build.executable.string() + " --until 0.001 --set a=0.1 2>&1";
  std::string printed;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) printed += buffer;
    EXPECT_EQ(pclose(pipe), 0) << printed;
  }
  EXPECT_NE(printed.find(expected), std::string::npos) << printed;
}

// A hundred thousand signals, each reading the one before, declared last to first so that the
// schedule has to reverse them: check, emit and the graph succeed, in data-flow order.
TEST(LongChains, HundredThousandSignalChainChecksEmitsAndGraphs) {
  const int n = 100000;
  std::string text =
      "system S(a: real = 1) {\n  output y: real = s" + std::to_string(n - 1) + ";\n";
  for (int i = n - 1; i > 0; --i) {
    text += "  signal s" + std::to_string(i) + ": real = s" + std::to_string(i - 1) + " + 1;\n";
  }
  text += "  signal s0: real = a;\n}\n";
  const Output out = compile_on_small_stack("signal_chain.dnd", text);
  ASSERT_EQ(out.first_error, "");
  const auto first = out.cpp.find("s1 = s0 + 1.0;");
  const auto last = out.cpp.find("s99999 = s99998 + 1.0;");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(last, std::string::npos);
  EXPECT_LT(out.cpp.find("s0 = a;"), first);
  EXPECT_LT(first, last);
  EXPECT_NE(out.dot.find("digraph"), std::string::npos);
  EXPECT_NE(out.source_dot.find("digraph"), std::string::npos);
  EXPECT_NE(out.dot.find("-> s"), std::string::npos);
}

// A loop through a hundred thousand signals is reported, once, on a small stack.
TEST(LongChains, HundredThousandSignalLoopIsReported) {
  const int n = 100000;
  std::string text = "system S(a: real = 1) {\n  output y: real = s0;\n";
  for (int i = 0; i < n; ++i) {
    text +=
        "  signal s" + std::to_string(i) + ": real = s" + std::to_string((i + 1) % n) + " + 1;\n";
  }
  text += "}\n";
  const Output out = compile_on_small_stack("signal_loop.dnd", text);
  EXPECT_NE(out.first_error.find("instantaneous loop"), std::string::npos)
      << out.first_error.substr(0, 200);
}

}  // namespace
