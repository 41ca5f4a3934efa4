#include "compiler/jit/llvm_expression.hpp"

#include "compiler/diagnostics.hpp"

#include <llvm/IR/Intrinsics.h>

namespace dyson::compiler::jit {

namespace {

using ir::Function;
using ir::Op;

// The function the generated C++ calls for each DND function (std::sin is libm's sin, ...);
// the runtime's own by their C names (runtime/dnd_abi.hpp), whose definitions the engine links
// into the module from the runtime's bitcode and inlines (runtime_bitcode.hpp).
const char* function_symbol(Function f) {
  switch (f) {
    case Function::sin: return "sin";
    case Function::cos: return "cos";
    case Function::tan: return "tan";
    case Function::asin: return "asin";
    case Function::acos: return "acos";
    case Function::atan: return "atan";
    case Function::atan2: return "atan2";
    case Function::sinh: return "sinh";
    case Function::cosh: return "cosh";
    case Function::tanh: return "tanh";
    case Function::exp: return "exp";
    case Function::log: return "log";
    case Function::log10: return "log10";
    case Function::sqrt: return "sqrt";
    case Function::abs: return "fabs";
    case Function::floor: return "floor";
    case Function::ceil: return "ceil";
    case Function::min: return "fmin";
    case Function::max: return "fmax";
    case Function::pow: return "pow";
    case Function::hypot: return "hypot";
    case Function::sgn: return "dyson_sgn";
    case Function::sign: return "dyson_sign";
    case Function::clamp: return "dyson_clamp";
    case Function::to_int: return "trunc";
    case Function::wrap: return "dyson_wrap";
    case Function::deg: return "dyson_deg";
    case Function::rad: return "dyson_rad";
  }
  throw InternalError("JIT: a function without a symbol");
}

}  // namespace

llvm::Value* LlvmExpression::as_double(llvm::Value* v) {
  if (v->getType()->isIntegerTy(1)) return builder_.CreateUIToFP(v, builder_.getDoubleTy());
  return v;
}

llvm::Value* LlvmExpression::function(Function f, const std::vector<llvm::Value*>& arguments) {
  // Exact operations (correctly rounded or exact by IEEE 754, whoever computes them) as LLVM's
  // intrinsics, which become instructions: the C++ compilers inline them too.
  llvm::Intrinsic::ID exact = llvm::Intrinsic::not_intrinsic;
  switch (f) {
    case Function::sqrt: exact = llvm::Intrinsic::sqrt; break;
    case Function::abs: exact = llvm::Intrinsic::fabs; break;
    case Function::floor: exact = llvm::Intrinsic::floor; break;
    case Function::ceil: exact = llvm::Intrinsic::ceil; break;
    case Function::to_int: exact = llvm::Intrinsic::trunc; break;
    case Function::pow: return power(as_double(arguments.at(0)), as_double(arguments.at(1)));
    case Function::sgn:
    case Function::sign:
    case Function::clamp:
    case Function::wrap:
    case Function::deg:
    case Function::rad: return call_runtime(function_symbol(f), arguments);
    default: return call(function_symbol(f), arguments);
  }
  return builder_.CreateUnaryIntrinsic(exact, as_double(arguments.at(0)));
}

llvm::CallInst* LlvmExpression::call_runtime(const char* name,
                                             const std::vector<llvm::Value*>& arguments) {
  std::vector<llvm::Type*> types(arguments.size(), builder_.getDoubleTy());
  auto* type = llvm::FunctionType::get(builder_.getDoubleTy(), types, false);
  const llvm::FunctionCallee callee = module_.getOrInsertFunction(name, type);
  std::vector<llvm::Value*> doubles;
  for (auto* a : arguments) doubles.push_back(as_double(a));
  return builder_.CreateCall(callee, doubles);
}

llvm::Value* LlvmExpression::call(const char* name, const std::vector<llvm::Value*>& arguments) {
  llvm::CallInst* result = call_runtime(name, arguments);
  // The library's function itself, never LLVM's idea of it: LLVM turns fmin into minnum, whose
  // zero of either sign differs from libm's fmin(0, -0) (tests/compiler/jit).
  result->addFnAttr(llvm::Attribute::NoBuiltin);
  return result;
}

llvm::Value* LlvmExpression::power(llvm::Value* a, llvm::Value* b) {
  // As GCC and Clang fold std::pow without -ffast-math: a constant exponent of 2, -1, 1 or 0 is
  // a * a, 1 / a, a or 1 (exact where pow is correctly rounded, and the AOT path computes
  // these), any other exponent the library's pow.
  if (const auto* exponent = llvm::dyn_cast<llvm::ConstantFP>(b)) {
    const llvm::APFloat& e = exponent->getValueAPF();
    const auto is = [&](double v) {
      return e.compare(llvm::APFloat(v)) == llvm::APFloat::cmpEqual;
    };
    if (is(2.0)) return builder_.CreateFMul(a, a);
    if (is(-1.0)) return builder_.CreateFDiv(llvm::ConstantFP::get(builder_.getDoubleTy(), 1.0), a);
    if (is(1.0)) return a;
    if (is(0.0)) return llvm::ConstantFP::get(builder_.getDoubleTy(), 1.0);
  }
  return call("pow", {a, b});
}

llvm::Value* LlvmExpression::binary(Op op, llvm::Value* a, llvm::Value* b) {
  if (ir::is_logical(op)) {
    return op == Op::logical_and ? builder_.CreateAnd(a, b) : builder_.CreateOr(a, b);
  }
  if (ir::is_comparison(op)) {
    // Two bools compare as the ints C++ promotes them to; otherwise as doubles.
    if (a->getType()->isIntegerTy(1) && b->getType()->isIntegerTy(1)) {
      switch (op) {
        case Op::equal: return builder_.CreateICmpEQ(a, b);
        case Op::not_equal: return builder_.CreateICmpNE(a, b);
        case Op::less: return builder_.CreateICmpULT(a, b);
        case Op::less_equal: return builder_.CreateICmpULE(a, b);
        case Op::greater: return builder_.CreateICmpUGT(a, b);
        default: return builder_.CreateICmpUGE(a, b);
      }
    }
    a = as_double(a);
    b = as_double(b);
    switch (op) {
      case Op::equal: return builder_.CreateFCmpOEQ(a, b);
      case Op::not_equal: return builder_.CreateFCmpUNE(a, b);
      case Op::less: return builder_.CreateFCmpOLT(a, b);
      case Op::less_equal: return builder_.CreateFCmpOLE(a, b);
      case Op::greater: return builder_.CreateFCmpOGT(a, b);
      default: return builder_.CreateFCmpOGE(a, b);
    }
  }
  a = as_double(a);
  b = as_double(b);
  switch (op) {
    case Op::add: return builder_.CreateFAdd(a, b);
    case Op::subtract: return builder_.CreateFSub(a, b);
    case Op::multiply: return builder_.CreateFMul(a, b);
    case Op::divide: return builder_.CreateFDiv(a, b);
    case Op::modulo: return call("fmod", {a, b});
    case Op::power: return power(a, b);
    default: throw InternalError("JIT: an operator without code");
  }
}

llvm::Value* LlvmExpression::node(const ir::Expr& e, const std::vector<llvm::Value*>& operands) {
  switch (e.kind) {
    case ir::ExprKind::constant:
      if (e.type == ir::Type::boolean) return builder_.getInt1(e.value != 0);
      return llvm::ConstantFP::get(builder_.getDoubleTy(), e.value);
    case ir::ExprKind::ref: return ref_(e);
    case ir::ExprKind::unary:
      if (e.op == Op::logical_not) return builder_.CreateNot(operands[0]);
      return builder_.CreateFNeg(as_double(operands[0]));
    case ir::ExprKind::binary: {
      llvm::Value* value = binary(e.op, operands[0], operands[1]);
      return comparison_ && ir::is_comparison(e.op) ? comparison_(e, value) : value;
    }
    case ir::ExprKind::select: {
      llvm::Value* a = operands[1];
      llvm::Value* b = operands[2];
      if (e.type != ir::Type::boolean) {
        a = as_double(a);
        b = as_double(b);
      }
      return builder_.CreateSelect(operands[0], a, b);
    }
    case ir::ExprKind::call: return function(e.function, operands);
  }
  throw InternalError("JIT: an expression kind without code");
}

llvm::Value* LlvmExpression::emit(const ir::Expr& root) {
  struct Visit {
    const ir::Expr* e;
    std::size_t next = 0;
  };
  std::vector<Visit> stack{{&root}};
  while (!stack.empty()) {
    Visit& top = stack.back();
    if (done_.count(top.e)) {
      stack.pop_back();
      continue;
    }
    if (top.next < top.e->operands.size()) {
      const ir::Expr* child = top.e->operands[top.next++].get();
      if (!done_.count(child)) stack.push_back({child});
      continue;
    }
    std::vector<llvm::Value*> operands;
    for (const auto& o : top.e->operands) operands.push_back(done_.at(o.get()));
    done_[top.e] = node(*top.e, operands);
    stack.pop_back();
  }
  return done_.at(&root);
}

}  // namespace dyson::compiler::jit
