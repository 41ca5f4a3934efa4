// Internal to compiler/jit/: Dyson IR expressions as LLVM IR, computing exactly what the
// generated C++ computes (codegen/cpp_expression): doubles for real and int values, i1 for
// bools (0 or 1 where a number is needed, as C++ promotes them), C++'s comparisons (ordered,
// but != unordered), the same libm functions, and the runtime's functions by their C names
// (runtime/dnd_abi.hpp), which the engine links in from the runtime's bitcode and inlines
// (runtime_bitcode.hpp). No fast-math flags, so no contraction and no reassociation.
#pragma once

#include "compiler/ir/expr.hpp"

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include <functional>
#include <unordered_map>

namespace dyson::compiler::jit {

class LlvmExpression {
 public:
  // The value of a reference node: an i1 if its type is bool, else a double.
  using RefValue = std::function<llvm::Value*(const ir::Expr& ref)>;
  // The value of a comparison node given its computed i1: where it is a zero crossing, the
  // value forced at an event (runtime/dnd_math.hpp's crossing()); null: as computed.
  using ComparisonValue = std::function<llvm::Value*(const ir::Expr& comparison, llvm::Value*)>;

  LlvmExpression(llvm::IRBuilder<>& builder, llvm::Module& module, RefValue ref,
                 ComparisonValue comparison = nullptr)
      : builder_(builder),
        module_(module),
        ref_(std::move(ref)),
        comparison_(std::move(comparison)) {}

  // Emits `e` at the builder's insertion point: an i1 if e is bool, else a double. Without
  // recursion (a chain of a million terms is a tree a million deep); a subtree shared by two
  // parents, or by two calls, is emitted once, so one LlvmExpression serves one function.
  llvm::Value* emit(const ir::Expr& e);
  // How many nodes have been emitted.
  std::size_t size() const { return done_.size(); }
  // `v` as a double (a bool as 0 or 1).
  llvm::Value* as_double(llvm::Value* v);

 private:
  llvm::Value* node(const ir::Expr& e, const std::vector<llvm::Value*>& operands);
  llvm::Value* binary(ir::Op op, llvm::Value* a, llvm::Value* b);
  llvm::Value* function(ir::Function f, const std::vector<llvm::Value*>& arguments);
  llvm::Value* power(llvm::Value* a, llvm::Value* b);
  // A call of libm's `name`, never as LLVM's builtin; of the runtime's, by its C name.
  llvm::Value* call(const char* name, const std::vector<llvm::Value*>& arguments);
  llvm::CallInst* call_runtime(const char* name, const std::vector<llvm::Value*>& arguments);

  llvm::IRBuilder<>& builder_;
  llvm::Module& module_;
  RefValue ref_;
  ComparisonValue comparison_;
  std::unordered_map<const ir::Expr*, llvm::Value*> done_;
};

}  // namespace dyson::compiler::jit
