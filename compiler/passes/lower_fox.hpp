// Internal to passes/lower: FOX learning units. A unit becomes a FoxBlock (inputs with their
// ranges, error, gate, optional hold, constant settings) and a discrete state holding its output,
// readable as `NAME.y`.
#pragma once

#include "compiler/passes/lower_expression.hpp"

namespace dyson::compiler::passes {

void declare_fox(const SourceFile& file, const ast::Fox& syntax, ir::Module& module, Scope& scope);
void define_fox(const SourceFile& file, const ast::Fox& syntax, ir::Module& module, Scope& scope,
                Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
