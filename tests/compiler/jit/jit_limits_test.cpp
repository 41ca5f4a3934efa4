// Long flat input through the JIT (issue 12's limits, issue 17's code generator): a sum of a
// hundred thousand terms is one expression a hundred thousand levels deep, and a hundred
// thousand signals in a chain are as many statements; both compile on the calling thread's
// small stack (no recursion over their depth, in Dyson or in LLVM), and compute what the DND
// says, adding left to right.
#include "compiler/driver/compilation.hpp"
#include "compiler/jit/jit_network.hpp"
#include "tests/compiler/small_stack.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::testing::kSmallStack;
using dyson::compiler::testing::on_small_stack;

// Every parameter at its default but `a`.
class SetA final : public dyson::runtime::ParameterSource {
 public:
  explicit SetA(double a) : a_(a) {}
  double real(std::string_view name, double default_value) override {
    return name == "a" ? a_ : default_value;
  }

 private:
  double a_;
};

// The value of output `x` of the system in `text` with a = `a`, compiled by the JIT and
// evaluated once at t = 0, everything on a small stack.
double jit_value(const std::string& name, const std::string& text, double a) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "jit_limits";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  double x = 0;
  on_small_stack(kSmallStack, [&] {
    dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
    ASSERT_TRUE(c.load(path) && c.check());
    const auto network = c.network();
    ASSERT_TRUE(network);
    const auto jit = dyson::compiler::jit::make_jit_network(*network, {{}, 0});
    SetA parameters(a);
    jit->bind_parameters(parameters);
    jit->reset();
    std::vector<double> states(jit->num_states());
    jit->initial_state(states.data());
    dyson::runtime::PlantIO io;
    jit->evaluate(0, states.data(), io);
    for (const auto& s : jit->signals()) {
      if (std::string_view(s.name) == "x") x = *static_cast<const double*>(s.value);
    }
  });
  return x;
}

// 0.1 added 100,000 times in the DND's order is 10000.000000018848, not 10000.
TEST(JitLimits, HundredThousandTermSumAddsLeftToRight) {
  std::string sum = "a";
  for (int i = 1; i < 100000; ++i) sum += " + a";
  EXPECT_EQ(
      jit_value("sum.dnd", "system S(a: real = 1) {\n  output x: real = " + sum + ";\n}\n", 0.1),
      10000.000000018848);
}

TEST(JitLimits, HundredThousandSignalChain) {
  const int n = 100000;
  std::string text =
      "system S(a: real = 1) {\n  output x: real = s" + std::to_string(n - 1) + ";\n";
  for (int i = n - 1; i > 0; --i) {
    text += "  signal s" + std::to_string(i) + ": real = s" + std::to_string(i - 1) + " + 1;\n";
  }
  text += "  signal s0: real = a;\n}\n";
  EXPECT_EQ(jit_value("chain.dnd", text, 0.5), 0.5 + (n - 1));
}

}  // namespace
