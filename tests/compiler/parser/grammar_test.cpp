// The parser against hostile input: flat chains of any length parse without recursion, nesting
// stops at the documented limit with a located error, nothing throws, and no syntax error
// shows a C++ name.
#include "compiler/parser/grammar.hpp"

#include "compiler/driver/compilation.hpp"
#include "tests/compiler/small_stack.hpp"
#include "tests/support/sanitizer_build.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::Compilation;
using dyson::compiler::parser::kNestingLimit;
using dyson::compiler::parser::kSourceSizeLimit;
using dyson::compiler::parser::parse;
using dyson::compiler::parser::ParseResult;
using dyson::compiler::testing::on_small_stack;

const std::string kPrefix = "system S(a: real = 1) {\n  output x: real = ";

std::string system_with(const std::string& expression, const std::string& type = "real") {
  return "system S(a: real = 1) {\n  output x: " + type + " = " + expression + ";\n}\n";
}

std::string repeated(const std::string& piece, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += piece;
  return out;
}

// Each way of nesting one level: parentheses, unary minus, `not`, `if` within `else`, calls.
struct Nesting {
  const char* name;
  std::function<std::string(int)> program;
};

const std::vector<Nesting>& nestings() {
  static const std::vector<Nesting> all{
      {"parentheses", [](int n) { return system_with(repeated("(", n) + "a" + repeated(")", n)); }},
      {"negation", [](int n) { return system_with(repeated("- ", n) + "a"); }},
      {"not", [](int n) { return system_with(repeated("not ", n) + "a > 0", "bool"); }},
      {"if", [](int n) { return system_with(repeated("if a > 0 then 1 else ", n) + "0"); }},
      {"calls", [](int n) { return system_with(repeated("abs(", n) + "a" + repeated(")", n)); }},
  };
  return all;
}

// Compiles `text` as a file of its own through check and emit; returns the first error.
std::string compile_text(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "parser";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  Compilation c({dyson::compiler::default_library_path(), ""});
  if (c.load(path) && c.check()) {
    if (auto network = c.network()) c.emit(*network);
  }
  const auto& all = c.diagnostics().all();
  return all.empty() ? std::string() : dyson::compiler::format_diagnostic(all.front());
}

// At the limit, each kind of nesting parses, checks and emits.
TEST(ParserLimits, NestingAtTheLimitCompiles) {
  for (const auto& nesting : nestings()) {
    EXPECT_EQ(compile_text(std::string("at_limit_") + nesting.name + ".dnd",
                           nesting.program(kNestingLimit)),
              "")
        << nesting.name;
  }
}

// One level past it, each kind is a located error that names the limit, at the level too many.
TEST(ParserLimits, NestingPastTheLimitIsALocatedError) {
  for (const auto& nesting : nestings()) {
    const std::string text = nesting.program(kNestingLimit + 1);
    const ParseResult result = parse(text);
    ASSERT_FALSE(result.file) << nesting.name;
    EXPECT_NE(result.error_message.find("nested more than 256 levels deep"), std::string::npos)
        << nesting.name << ": " << result.error_message;
    EXPECT_NE(result.error_message.find("docs/language.md"), std::string::npos);
    // The error points at the opening of the level past the limit, on the expression's line.
    EXPECT_GT(result.error_offset, kPrefix.size()) << nesting.name;
    EXPECT_LT(result.error_offset, text.find(";\n}")) << nesting.name;
  }
  // Parentheses: exactly at the 257th '('.
  const ParseResult parens = parse(nestings()[0].program(kNestingLimit + 1));
  EXPECT_EQ(parens.error_offset, kPrefix.size() + kNestingLimit);
}

// Brackets and machines within states count too, and far deeper input is refused as fast.
TEST(ParserLimits, BracketsMachinesAndDeepInputStopAtTheLimit) {
  const int n = kNestingLimit + 1;
  EXPECT_NE(parse(system_with("sum(" + repeated("[", n) + "a" + repeated("]", n) + ")"))
                .error_message.find("nesting limit"),
            std::string::npos);
  std::string machines = "system S() {\n  output y: real = 0;\n";
  for (int i = 0; i <= n; ++i)
    machines += "machine m" + std::to_string(i) + " initial s { state s {\n";
  for (int i = 0; i <= n; ++i) machines += "} }\n";
  machines += "}\n";
  EXPECT_NE(parse(machines).error_message.find("nesting limit"), std::string::npos);
  for (const auto& nesting : nestings()) {
    EXPECT_NE(parse(nesting.program(100000)).error_message.find("nesting limit"), std::string::npos)
        << nesting.name;
  }
}

// The parser's stack stays bounded by the limit: the deepest legal nesting, and input nested a
// hundred thousand deep, parse on a 2 MiB stack (a quarter of the usual 8 MiB).
TEST(ParserLimits, DeepestNestingFitsASmallStack) {
  for (const auto& nesting : nestings()) {
    for (const int depth : {kNestingLimit, 100000}) {
      bool parsed = false;
      const std::string text = nesting.program(depth);
      on_small_stack(std::size_t{2} << 20, [&] { parsed = parse(text).file.has_value(); });
      EXPECT_EQ(parsed, depth <= kNestingLimit) << nesting.name << " " << depth;
    }
  }
}

// A million terms of each left-to-right chain, `^` included, and a million arguments parse on
// a small stack: chains are flat lists, never recursion. Under the sanitizers 100,000 (40 s
// there otherwise), still far deeper than recursion on a 2 MiB stack could go.
TEST(ParserLimits, MillionTermChainsParseWithoutRecursion) {
  const int n = dyson::test_support::kSanitizerBuild ? 100000 : 1000000;
  const std::vector<std::string> programs{
      system_with("a" + repeated(" + a", n - 1)),
      system_with("a" + repeated(" * a", n - 1)),
      system_with("a" + repeated(" ^ a", n - 1)),
      system_with("a > 0" + repeated(" and a > 0", n - 1), "bool"),
      system_with("max(a" + repeated(", a", n - 1) + ")"),
  };
  for (const auto& text : programs) {
    bool parsed = false;
    on_small_stack(std::size_t{2} << 20, [&] { parsed = parse(text).file.has_value(); });
    EXPECT_TRUE(parsed) << text.substr(0, 60);
  }
}

// A text past the size limit is refused before it is parsed.
TEST(ParserLimits, SourcePastTheSizeLimitIsRefused) {
  const ParseResult result = parse(std::string(kSourceSizeLimit + 1, ' '));
  EXPECT_FALSE(result.file);
  EXPECT_NE(result.error_message.find("limited to 64 MiB"), std::string::npos)
      << result.error_message;
  EXPECT_TRUE(parse(std::string(1000, ' ')).file);
}

// Unterminated comments anywhere are located errors, never exceptions.
TEST(ParserErrors, UnterminatedCommentsAreLocated) {
  for (const std::string text : {"/*", "/* x", "module M() {}\n/* never", "module M() { /* x",
                                 "/* a */ /* b", "// ok\n/*"}) {
    ParseResult result;
    EXPECT_NO_THROW(result = parse(text)) << text;
    EXPECT_FALSE(result.file) << text;
    EXPECT_NE(result.error_message.find("comment is never closed"), std::string::npos) << text;
    EXPECT_EQ(result.error_offset, text.rfind("/*")) << text;
  }
  // `/*` inside a string or a line comment opens nothing.
  EXPECT_TRUE(parse("import \"a/*b.dnd\";\n// /* no\n").file);
}

// Every syntax golden's message is DND: no C++ type, namespace or mangled name.
TEST(ParserErrors, NoSyntaxErrorShowsACppName) {
  fs::current_path(DYSON_SOURCE_DIR);
  int checked = 0;
  for (const auto& entry : fs::directory_iterator("tests/compiler/golden")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("fail_syntax_", 0) != 0 || entry.path().extension() != ".dnd") continue;
    Compilation c({dyson::compiler::default_library_path(), ""});
    c.load(entry.path());
    ASSERT_FALSE(c.diagnostics().all().empty()) << name;
    for (const auto& d : c.diagnostics().all()) {
      for (const char* cpp : {"boost", "spirit", "x3::", "N5", "::", "typeinfo"}) {
        EXPECT_EQ(d.message.find(cpp), std::string::npos) << name << ": " << d.message;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

// Every prefix of texts full of the slips the hints look for (a file cut anywhere, a slip at the
// very start or end) parses without throwing, and its error and hint lie inside the text: the
// error on a token or just past the last one, the hint on the slip.
TEST(ParserErrors, HintsStayInsideAnyPrefixOfTheText) {
  const std::string texts[] = {
      "system S {\n  machine m initial a {\n    state a { entry k = 1; -> b when x = 1; }\n  }\n"
      "  x := a ** 2 && !b || c; /* c */ y = f(a; b);\n};\n",
      "System S { \"unterminated\n = := ** ! & | ; entry",
  };
  int hints = 0;
  for (const std::string& text : texts) {
    for (std::size_t n = 0; n <= text.size(); ++n) {
      const std::string prefix = text.substr(0, n);
      ParseResult result;
      EXPECT_NO_THROW(result = parse(prefix)) << prefix;
      if (result.file) continue;
      EXPECT_LE(result.error_offset, prefix.size()) << prefix;
      if (result.hint.empty()) continue;
      ++hints;
      EXPECT_LT(result.hint_offset, prefix.size()) << prefix;
      EXPECT_EQ(std::string(" \t\n").find(prefix[result.hint_offset]), std::string::npos)
          << prefix;  // on the slip itself, never on a blank
    }
  }
  EXPECT_GT(hints, 20);  // the prefixes do reach the slips
}

}  // namespace
