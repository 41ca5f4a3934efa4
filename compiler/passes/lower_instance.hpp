// Internal to passes/lower: an instance's connections, lowered in its parent's scope.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/parser/ast.hpp"
#include "compiler/passes/lower_expression.hpp"

namespace dyson::compiler::passes {

// Binds `syntax`'s parameters (constants over `parent`'s parameters) and inputs (signal
// expressions of `parent`) to `inst`, by name or by position, and reports missing, unknown,
// doubled and mistyped ones. A vector input is one port, connected element by element.
// Precondition: inst.module is set; every instance of `parent` is declared (connections may read
// any of them).
void connect_instance(const SourceFile& file, Scope& scope, const ir::Module& parent,
                      ir::Instance& inst, const ast::Instance& syntax, Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
