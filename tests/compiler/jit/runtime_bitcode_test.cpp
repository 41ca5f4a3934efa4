// The runtime's math in the JIT (compiler/jit/runtime_bitcode.hpp): linked into a module, the
// definitions of runtime/dnd_abi.hpp are internal copies compiled for the host; the JIT's sgn,
// sign, clamp, wrap, deg and rad compute what g++ makes of dnd_math.hpp, bit for bit (NaNs
// too), at zeros of both signs, NaN, infinities, wrap's ties, tiny and huge numbers, under -O2
// and under the quick compile; and in both the machine code holds no call to them and no copy
// of them: they were inlined.
#include "compiler/jit/runtime_bitcode.hpp"
#include "compiler/jit/jit_engine.hpp"
#include "compiler/jit/llvm_expression.hpp"
#include "runtime/dnd_math.hpp"
#include "tests/support/dyson_run.hpp"

#include <gtest/gtest.h>
#include <llvm/Object/ObjectFile.h>
#include <llvm/Support/Host.h>
#include <llvm/Support/MemoryBuffer.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace dyson::compiler::jit {
namespace {

namespace fs = std::filesystem;
using ir::ExprPtr;
using ir::Function;

constexpr double kPi = std::numbers::pi;
const SourceLocation kNowhere{};

// The C names of runtime/dnd_abi.hpp, each defined by the bitcode.
const char* const kRuntimeFunctions[] = {"dyson_sgn",  "dyson_sign", "dyson_clamp",
                                         "dyson_wrap", "dyson_deg",  "dyson_rad"};

// The compiled function writes the six functions of in[0] (clamp between in[1] and in[2]).
constexpr int kOutputs = 6;
using Compiled = void(const double* in, double* out);

// The outputs as g++ computes them from runtime/dnd_math.hpp, as the generated C++ does.
std::array<double, kOutputs> expected(const double* in) {
  return {runtime::sgn(in[0]),  runtime::sign(in[0]), runtime::clamp(in[0], in[1], in[2]),
          runtime::wrap(in[0]), runtime::deg(in[0]),  runtime::rad(in[0])};
}

// `name`: the outputs above, emitted by LlvmExpression as the network's kernels emit them.
std::unique_ptr<llvm::Module> runtime_calls(llvm::LLVMContext& context, const std::string& name) {
  auto module = std::make_unique<llvm::Module>(name, context);
  llvm::IRBuilder<> builder(context);
  llvm::Type* real = builder.getDoubleTy();
  llvm::Type* pointer = llvm::Type::getDoublePtrTy(context);
  auto* type = llvm::FunctionType::get(builder.getVoidTy(), {pointer, pointer}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, *module);
  builder.SetInsertPoint(llvm::BasicBlock::Create(context, "entry", f));
  const auto slot = [&](llvm::Value* array, int k) {
    return builder.CreateConstGEP1_64(real, array, static_cast<std::uint64_t>(k));
  };
  llvm::Value* in = f->getArg(0);
  llvm::Value* out = f->getArg(1);
  LlvmExpression expression(builder, *module, [&](const ir::Expr& ref) -> llvm::Value* {
    return builder.CreateLoad(real, slot(in, ref.ref.index));
  });
  const auto input = [](int k) {
    return ir::reference({ir::RefKind::signal, k, 0}, ir::Type::real, kNowhere);
  };
  const ExprPtr x = input(0);
  const std::vector<ExprPtr> calls{ir::call(Function::sgn, {x}, kNowhere),
                                   ir::call(Function::sign, {x}, kNowhere),
                                   ir::call(Function::clamp, {x, input(1), input(2)}, kNowhere),
                                   ir::call(Function::wrap, {x}, kNowhere),
                                   ir::call(Function::deg, {x}, kNowhere),
                                   ir::call(Function::rad, {x}, kNowhere)};
  for (std::size_t k = 0; k < calls.size(); ++k) {
    builder.CreateStore(expression.emit(*calls[k]), slot(out, static_cast<int>(k)));
  }
  builder.CreateRetVoid();
  return module;
}

// The special values: zeros, NaNs and infinities of both signs; pi and its odd multiples that
// are doubles (3 pi, 5 pi: ties of wrap's remainder, which rounds k to even) and their
// neighbours; whole turns; subnormal, tiny and huge numbers.
std::vector<double> specials() {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v{0.0,
                        1.0,
                        0.5,
                        kPi,
                        3 * kPi,
                        5 * kPi,
                        std::nextafter(kPi, inf),
                        std::nextafter(kPi, 0.0),
                        2 * kPi,
                        kPi / 2,
                        90.0,
                        180.0,
                        5e-324,
                        1e-310,
                        std::numeric_limits<double>::min(),
                        1e-300,
                        1e-17,
                        1e16,
                        9007199254740993.0,
                        1e300,
                        std::numeric_limits<double>::max(),
                        inf,
                        nan};
  const std::size_t positives = v.size();
  for (std::size_t i = 0; i < positives; ++i) v.push_back(-v[i]);
  return v;
}

// The same bits, NaNs included: a NaN's sign shows in a trace ("-nan").
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The symbols of the object files in `directory` (the JIT's cache), by name.
std::set<std::string> object_symbols(const fs::path& directory) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(directory)) {
    if (entry.path().extension() != ".o") continue;
    auto buffer = llvm::MemoryBuffer::getFile(entry.path().string());
    if (!buffer) continue;
    auto object = llvm::object::ObjectFile::createObjectFile((*buffer)->getMemBufferRef());
    if (!object) {
      ADD_FAILURE() << entry.path() << ": " << llvm::toString(object.takeError());
      continue;
    }
    for (const auto& symbol : (*object)->symbols()) {
      auto name = symbol.getName();
      if (name) {
        names.insert(name->str());
      } else {
        llvm::consumeError(name.takeError());
      }
    }
  }
  return names;
}

class RuntimeBitcode : public testing::TestWithParam<bool> {};

// Linked in, each function is an internal, always-inlined copy that cannot unwind, without
// clang's target CPU and features (nor any other of its string attributes); a module that calls
// none of them gets nothing.
TEST(RuntimeBitcodeLink, DefinesWhatAModuleDeclaresAsInternalCopiesForItsTarget) {
  llvm::LLVMContext context;
  auto module = runtime_calls(context, "calls");
  module->setTargetTriple(llvm::sys::getProcessTriple());
  if (auto error = link_runtime(*module)) FAIL() << llvm::toString(std::move(error));
  for (const char* name : kRuntimeFunctions) {
    const llvm::Function* f = module->getFunction(name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_FALSE(f->isDeclaration()) << name;
    EXPECT_TRUE(f->hasInternalLinkage()) << name;
    EXPECT_TRUE(f->hasFnAttribute(llvm::Attribute::AlwaysInline)) << name;
    EXPECT_TRUE(f->doesNotThrow()) << name << " could unwind (compiler/CMakeLists.txt)";
    for (const llvm::Attribute& a : f->getAttributes().getFnAttrs()) {
      EXPECT_FALSE(a.isStringAttribute()) << name << " keeps clang's " << a.getAsString();
    }
  }
  EXPECT_EQ(module->getModuleFlagsMetadata(), nullptr) << "clang's module flags came along";

  auto other = std::make_unique<llvm::Module>("none", context);
  auto* type = llvm::FunctionType::get(llvm::Type::getDoubleTy(context),
                                       {llvm::Type::getDoubleTy(context)}, false);
  other->getOrInsertFunction("sin", type);
  if (auto error = link_runtime(*other)) FAIL() << llvm::toString(std::move(error));
  EXPECT_EQ(other->getFunctionList().size(), 1u);
  EXPECT_FALSE(runtime_bitcode_hash().empty());
}

// GetParam(): the -O2 pipeline, else the quick compile.
TEST_P(RuntimeBitcode, ComputesDndMathBitForBitAndIsInlined) {
  test_support::WorkDirectory work;
  JitSettings settings;
  settings.optimised = GetParam();
  settings.cache_directory = work.file("cache");
  JitEngine engine(settings);
  auto context = std::make_unique<llvm::LLVMContext>();
  auto module = runtime_calls(*context, "runtime_calls");
  engine.add(std::move(module), std::move(context));
  Compiled* f = engine.function<Compiled>("runtime_calls");

  const std::vector<double> values = specials();
  int mismatches = 0, checked = 0;
  for (double x : values) {
    for (double lo : values) {
      for (double hi : values) {
        const double in[3] = {x, lo, hi};
        double out[kOutputs];
        f(in, out);
        const auto cpp = expected(in);
        for (int k = 0; k < kOutputs; ++k) {
          ++checked;
          if (!same_bits(out[k], cpp[static_cast<std::size_t>(k)]) && ++mismatches <= 5) {
            ADD_FAILURE() << "output " << k << " at (" << x << ", " << lo << ", " << hi << "): JIT "
                          << out[k] << ", dnd_math.hpp " << cpp[static_cast<std::size_t>(k)];
          }
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << checked;

  // The compiled function, calling libm's remainder (wrap's body is there) and nothing of the
  // runtime's: no call, and no copy left over.
  const std::set<std::string> symbols = object_symbols(work.file("cache"));
  EXPECT_TRUE(symbols.count("runtime_calls")) << "the object was not found";
  EXPECT_TRUE(symbols.count("remainder"));
  for (const std::string& s : symbols) {
    EXPECT_NE(s.rfind("dyson_", 0), 0u) << "'" << s << "' is left in the machine code";
  }
}

INSTANTIATE_TEST_SUITE_P(Pipelines, RuntimeBitcode, testing::Values(true, false),
                         [](const testing::TestParamInfo<bool>& p) {
                           return p.param ? "Optimised" : "Quick";
                         });

}  // namespace
}  // namespace dyson::compiler::jit
