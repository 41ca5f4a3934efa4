// Internal to passes/lower: the lowering of calls, the built-in functions, der(), lookup() and the
// blocks (calls that own state: integrate, pre, rising/falling/edge, hold, since, pulse, gate).
#pragma once

#include "compiler/ir/expr.hpp"
#include "compiler/parser/ast.hpp"
#include "compiler/passes/lower_expression.hpp"

#include <string_view>

namespace dyson::compiler::passes {

// A call inside an expression of `scope`, lowered as lower_expression.cpp lowers the expression
// around it: `target` is the signal the expression defines (or -1), `parameter_limit` >= 0 in
// constant mode. Returns nullptr after reporting an error.
ir::ExprPtr lower_call(Scope& scope, const ast::Call& call, int target, int parameter_limit);

// Whether `name` is a block: a call that owns state, like integrate or pre.
bool is_block(std::string_view name);

// A block call that is the whole definition of `signal` (`x = integrate(...)` makes x the state
// itself). Precondition: is_block(call.function.name).
ir::ExprPtr lower_block_definition(Scope& scope, const ast::Call& call, int signal);

}  // namespace dyson::compiler::passes
