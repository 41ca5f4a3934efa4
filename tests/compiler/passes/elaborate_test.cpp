// Elaboration's documented limits (docs/language.md, Limits; issue 12, class 1): instances
// within instances up to kInstanceDepthLimit deep elaborate, one more level is a located error;
// a few lines that instantiate modules within modules many times over stop at
// kNetworkBlockLimit with an error instead of exhausting memory.
#include "compiler/passes/elaborate.hpp"
#include "compiler/driver/compilation.hpp"
#include "tests/compiler/small_stack.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::passes::kInstanceDepthLimit;

struct Result {
  bool elaborated = false;
  std::string first_error;
};

Result elaborate(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "elaborate";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  Result result;
  dyson::compiler::testing::on_small_stack(dyson::compiler::testing::kSmallStack, [&] {
    dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
    result.elaborated = c.load(path) && c.check() && c.network().has_value();
    const auto& all = c.diagnostics().all();
    if (!all.empty()) result.first_error = dyson::compiler::format_diagnostic(all.front());
  });
  return result;
}

// M0 holds a signal; each Mk holds one instance of M(k-1); the system instantiates M(levels-1):
// `levels` instances within instances.
std::string chain_of_instances(int levels) {
  std::string text = "module M0 {\n  input u: real;\n  output y: real = u + 1;\n}\n";
  for (int k = 1; k < levels; ++k) {
    text += "module M" + std::to_string(k) + " {\n  input u: real;\n  instance i = M" +
            std::to_string(k - 1) + "(u);\n  output y: real = i.y;\n}\n";
  }
  text += "system S(a: real = 1) {\n  instance top = M" + std::to_string(levels - 1) +
          "(a);\n  output x: real = top.y;\n}\n";
  return text;
}

TEST(Elaborate, InstancesAtTheDepthLimitElaborate) {
  const Result r = elaborate("depth_limit.dnd", chain_of_instances(kInstanceDepthLimit));
  EXPECT_TRUE(r.elaborated) << r.first_error;
  EXPECT_EQ(r.first_error, "");
}

TEST(Elaborate, InstancesOneLevelPastTheDepthLimitAreALocatedError) {
  const Result r = elaborate("depth_past.dnd", chain_of_instances(kInstanceDepthLimit + 1));
  EXPECT_FALSE(r.elaborated);
  // The innermost instance, in M1, is the one too many.
  const int line_of_m1_instance = 7;
  EXPECT_NE(r.first_error.find(":" + std::to_string(line_of_m1_instance) +
                               ":12: error: instances nested more than 256 deep "
                               "(docs/language.md, Limits): instance 'i' of module M0 is one "
                               "level too many"),
            std::string::npos)
      << r.first_error;
}

// Each module holds two instances of the one before: 2^40 copies of M0 from 40 short modules.
TEST(Elaborate, ExponentialInstancesStopAtTheNetworkSizeLimit) {
  std::string text = "module M0 {\n  input u: real;\n  output y: real = u + 1;\n}\n";
  for (int k = 1; k <= 40; ++k) {
    const std::string inner = "M" + std::to_string(k - 1);
    text += "module M" + std::to_string(k) + " {\n  input u: real;\n  instance l = " + inner +
            "(u);\n  instance r = " + inner + "(u);\n  output y: real = l.y + r.y;\n}\n";
  }
  text += "system S(a: real = 1) {\n  instance top = M40(a);\n  output x: real = top.y;\n}\n";
  const Result r = elaborate("exponential.dnd", text);
  EXPECT_FALSE(r.elaborated);
  EXPECT_NE(r.first_error.find("error: the system's flat network grows past 1 million blocks "
                               "here (docs/language.md, Limits)"),
            std::string::npos)
      << r.first_error;
}

// 200 instances of a module whose output is a 100,000-term sum: 20 million terms in the flat
// network, stopped at the 16 million of kNetworkTermLimit (about 2.2 GB at that point).
TEST(Elaborate, ManyCopiesOfABigExpressionStopAtTheTermLimit) {
  std::string text = "module Big {\n  input u: real;\n  output y: real = u";
  for (int i = 1; i < 100000; ++i) text += " + u";
  text += ";\n}\nsystem S(a: real = 1) {\n";
  for (int i = 0; i < 200; ++i) text += "  instance b" + std::to_string(i) + " = Big(a);\n";
  text += "  output x: real = b0.y;\n}\n";
  const Result r = elaborate("terms.dnd", text);
  EXPECT_FALSE(r.elaborated);
  EXPECT_NE(r.first_error.find("error: the system's flat network grows past 16 million "
                               "expression terms here (docs/language.md, Limits)"),
            std::string::npos)
      << r.first_error;
}

}  // namespace
