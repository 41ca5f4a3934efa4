// Internal to passes/lower: the sizes of expressions over vector signals, found on the syntax
// tree before lowering, so that a size mismatch is reported once, where it is written, rather
// than once per element of the scalarised definition.
#pragma once

#include "compiler/parser/ast.hpp"
#include "compiler/passes/lower_expression.hpp"

namespace dyson::compiler::passes {

// The size of `e`: 0 for a scalar, N for a vector of N elements (a scalar combines with a vector
// by broadcasting). Reports vectors of different sizes combined (`[1, 2] + [1, 2, 3]`) and a
// vector literal with a vector item, and returns -1 then. lookup()'s tables are not vectors of
// the expression; sum(), dot() and norm() give scalars. Names are resolved in `scope` as
// lowering will; a name it does not know is left to lowering to report (size 0).
int expression_size(Scope& scope, const ast::Expression& e);

}  // namespace dyson::compiler::passes
