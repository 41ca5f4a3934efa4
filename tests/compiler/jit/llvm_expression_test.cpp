// The JIT's expressions (compiler/jit/) against what the generated C++ computes: each DND
// operator and function, on values that include zeros of both signs, infinities, NaN, huge and
// tiny numbers and whole numbers, bit for bit; bools promoted as C++ promotes them; a chain of
// 50,000 terms emitted without recursion and summed left to right.
#include "compiler/jit/llvm_expression.hpp"
#include "compiler/jit/jit_engine.hpp"
#include "runtime/dnd_math.hpp"
#include "tests/compiler/small_stack.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <random>

namespace dyson::compiler::jit {
namespace {

using ir::ExprPtr;
using ir::Function;
using ir::Op;
using ir::Type;

const SourceLocation kNowhere{};

// Input k of the compiled function: `in[k]`, a double (or, typed bool, in[k] != 0).
ExprPtr input(int k, Type type = Type::real) {
  return ir::reference({ir::RefKind::signal, k, 0}, type, kNowhere);
}

// `double f(const double* in)` compiled by the JIT from `e` (a bool result as 0 or 1).
using Compiled = double(const double*);

Compiled* compile(JitEngine& engine, const ExprPtr& e, const std::string& name) {
  auto context = std::make_unique<llvm::LLVMContext>();
  auto module = std::make_unique<llvm::Module>(name, *context);
  llvm::IRBuilder<> builder(*context);
  auto* type =
      llvm::FunctionType::get(builder.getDoubleTy(), {llvm::Type::getDoublePtrTy(*context)}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, *module);
  builder.SetInsertPoint(llvm::BasicBlock::Create(*context, "entry", f));
  llvm::Value* in = f->getArg(0);
  LlvmExpression expression(builder, *module, [&](const ir::Expr& ref) -> llvm::Value* {
    llvm::Value* slot = builder.CreateConstGEP1_64(builder.getDoubleTy(), in,
                                                   static_cast<std::uint64_t>(ref.ref.index));
    llvm::Value* value = builder.CreateLoad(builder.getDoubleTy(), slot);
    if (ref.type == Type::boolean) {
      return builder.CreateFCmpUNE(value, llvm::ConstantFP::get(builder.getDoubleTy(), 0.0));
    }
    return value;
  });
  builder.CreateRet(expression.as_double(expression.emit(*e)));
  engine.add(std::move(module), std::move(context));
  return engine.function<Compiled>(name);
}

// The same values bit for bit (two NaNs count as the same).
bool same(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

std::vector<std::array<double, 3>> samples() {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> special{0.0,
                                    -0.0,
                                    1.0,
                                    -1.0,
                                    0.5,
                                    2.0,
                                    3.0,
                                    -7.0,
                                    1e-310,
                                    1e300,
                                    -1e300,
                                    inf,
                                    -inf,
                                    nan,
                                    std::numbers::pi,
                                    -std::numbers::pi,
                                    1e9,
                                    0.1,
                                    1e-12,
                                    123.456,
                                    2.5,
                                    -2.5};
  std::vector<std::array<double, 3>> out;
  for (double a : special) {
    for (double b : special) out.push_back({a, b, 0.25});
  }
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> wide(-20, 20);
  for (int i = 0; i < 2000; ++i) out.push_back({wide(random), wide(random), wide(random)});
  return out;
}

struct Case {
  const char* name;
  ExprPtr expression;
  std::function<double(double, double, double)> cpp;  // as the generated C++ writes it
};

TEST(LlvmExpression, OperatorsAndFunctionsComputeWhatTheGeneratedCppComputes) {
  const ExprPtr a = input(0), b = input(1), c = input(2);
  const auto bin = [](Op op, ExprPtr x, ExprPtr y) { return ir::binary(op, x, y, kNowhere); };
  const auto fn = [](Function f, std::vector<ExprPtr> args) {
    return ir::call(f, std::move(args), kNowhere);
  };
  const auto truth = [](bool v) { return v ? 1.0 : 0.0; };
  std::vector<Case> cases{
      {"add", bin(Op::add, a, b), [](double x, double y, double) { return x + y; }},
      {"sub", bin(Op::subtract, a, b), [](double x, double y, double) { return x - y; }},
      {"mul_add", bin(Op::add, bin(Op::multiply, a, b), c),
       [](double x, double y, double z) { return x * y + z; }},  // never an FMA
      {"div", bin(Op::divide, a, b), [](double x, double y, double) { return x / y; }},
      {"mod", bin(Op::modulo, a, b), [](double x, double y, double) { return std::fmod(x, y); }},
      {"pow", bin(Op::power, a, b), [](double x, double y, double) { return std::pow(x, y); }},
      {"neg", ir::unary(Op::negate, a, kNowhere), [](double x, double, double) { return -x; }},
      {"lt", bin(Op::less, a, b), [&](double x, double y, double) { return truth(x < y); }},
      {"le", bin(Op::less_equal, a, b), [&](double x, double y, double) { return truth(x <= y); }},
      {"gt", bin(Op::greater, a, b), [&](double x, double y, double) { return truth(x > y); }},
      {"ge", bin(Op::greater_equal, a, b),
       [&](double x, double y, double) { return truth(x >= y); }},
      {"eq", bin(Op::equal, a, b), [&](double x, double y, double) { return truth(x == y); }},
      {"ne", bin(Op::not_equal, a, b), [&](double x, double y, double) { return truth(x != y); }},
      {"select", ir::select(bin(Op::less, a, b), bin(Op::multiply, a, c), b, kNowhere),
       [](double x, double y, double z) { return x < y ? x * z : y; }},
      {"logic",
       ir::select(bin(Op::logical_or, bin(Op::less, a, c),
                      ir::unary(Op::logical_not, bin(Op::greater, b, c), kNowhere)),
                  a, b, kNowhere),
       [](double x, double y, double z) { return x < z || !(y > z) ? x : y; }},
  };
  const std::vector<std::pair<Function, double (*)(double)>> one{
      {Function::sin, [](double x) { return std::sin(x); }},
      {Function::cos, [](double x) { return std::cos(x); }},
      {Function::tan, [](double x) { return std::tan(x); }},
      {Function::asin, [](double x) { return std::asin(x); }},
      {Function::acos, [](double x) { return std::acos(x); }},
      {Function::atan, [](double x) { return std::atan(x); }},
      {Function::sinh, [](double x) { return std::sinh(x); }},
      {Function::cosh, [](double x) { return std::cosh(x); }},
      {Function::tanh, [](double x) { return std::tanh(x); }},
      {Function::exp, [](double x) { return std::exp(x); }},
      {Function::log, [](double x) { return std::log(x); }},
      {Function::log10, [](double x) { return std::log10(x); }},
      {Function::sqrt, [](double x) { return std::sqrt(x); }},
      {Function::abs, [](double x) { return std::fabs(x); }},
      {Function::floor, [](double x) { return std::floor(x); }},
      {Function::ceil, [](double x) { return std::ceil(x); }},
      {Function::sgn, [](double x) { return runtime::sgn(x); }},
      {Function::sign, [](double x) { return runtime::sign(x); }},
      {Function::to_int, [](double x) { return std::trunc(x); }},
      {Function::wrap, [](double x) { return runtime::wrap(x); }},
      {Function::deg, [](double x) { return runtime::deg(x); }},
      {Function::rad, [](double x) { return runtime::rad(x); }},
  };
  for (const auto& [f, cpp] : one) {
    cases.push_back({"one", fn(f, {a}), [cpp = cpp](double x, double, double) { return cpp(x); }});
  }
  cases.push_back({"atan2", fn(Function::atan2, {a, b}),
                   [](double x, double y, double) { return std::atan2(x, y); }});
  // min and max are libm's fmin and fmax, called: which zero fmin(0, -0) gives is the library's
  // choice, and g++ expands std::fmin inline differently at -O1 and -O3 (it did here).
  static double (*volatile libm_fmin)(double, double) = &::fmin;
  static double (*volatile libm_fmax)(double, double) = &::fmax;
  cases.push_back({"min", fn(Function::min, {a, b}),
                   [](double x, double y, double) { return libm_fmin(x, y); }});
  cases.push_back({"max", fn(Function::max, {a, b}),
                   [](double x, double y, double) { return libm_fmax(x, y); }});
  cases.push_back({"hypot", fn(Function::hypot, {a, b}),
                   [](double x, double y, double) { return std::hypot(x, y); }});
  cases.push_back({"powf", fn(Function::pow, {a, b}),
                   [](double x, double y, double) { return std::pow(x, y); }});
  cases.push_back({"clamp", fn(Function::clamp, {a, b, c}),
                   [](double x, double y, double z) { return runtime::clamp(x, y, z); }});

  JitEngine engine;
  const auto inputs = samples();
  for (std::size_t k = 0; k < cases.size(); ++k) {
    Compiled* f = compile(engine, cases[k].expression, "case" + std::to_string(k));
    int mismatches = 0;
    for (const auto& in : inputs) {
      const double jit = f(in.data()), cpp = cases[k].cpp(in[0], in[1], in[2]);
      if (!same(jit, cpp) && ++mismatches <= 3) {
        ADD_FAILURE() << cases[k].name << " #" << k << " at (" << in[0] << ", " << in[1] << ", "
                      << in[2] << "): JIT " << jit << ", C++ " << cpp;
      }
    }
  }
}

// Bools: 0 or 1 where a number is needed, compared as ints with each other.
TEST(LlvmExpression, BoolsArePromotedAsCppPromotesThem) {
  const ExprPtr p = input(0, Type::boolean), q = input(1, Type::boolean), x = input(2);
  JitEngine engine;
  Compiled* scaled = compile(engine, ir::binary(Op::multiply, p, x, kNowhere), "scaled");
  Compiled* ordered = compile(engine, ir::binary(Op::less, p, q, kNowhere), "ordered");
  Compiled* negated = compile(engine, ir::unary(Op::negate, p, kNowhere), "negated");
  for (double u : {0.0, 1.0}) {
    for (double v : {0.0, 1.0}) {
      const double in[3] = {u, v, 2.5};
      const bool bu = u != 0, bv = v != 0;
      EXPECT_EQ(scaled(in), bu * 2.5);
      EXPECT_EQ(ordered(in), (bu < bv) ? 1.0 : 0.0);
      EXPECT_TRUE(same(negated(in), -static_cast<double>(bu)));  // -false is -0.0 in double
    }
  }
}

// in + 1/2 + 1/3 + ... + 1/50000, a left-leaning tree 50,000 deep: emitted by a loop, on a
// small stack, and added left to right as C++ adds it.
TEST(LlvmExpression, ALongChainNeedsNoRecursion) {
  constexpr int kTerms = 50'000;
  ExprPtr sum = input(0);
  for (int i = 1; i < kTerms; ++i) {
    sum = ir::binary(Op::add, sum, ir::constant(1.0 / (i + 1), Type::real, kNowhere), kNowhere);
  }
  double jit = 0;
  testing::on_small_stack(testing::kSmallStack, [&] {
    JitEngine engine;
    const double in[1] = {0.5};
    jit = compile(engine, sum, "chain")(in);
  });
  double cpp = 0.5;
  for (int i = 1; i < kTerms; ++i) cpp = cpp + 1.0 / (i + 1);
  EXPECT_TRUE(same(jit, cpp)) << jit << " " << cpp;
}

}  // namespace
}  // namespace dyson::compiler::jit
