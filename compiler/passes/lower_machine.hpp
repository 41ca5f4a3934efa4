// Internal to passes/lower: state machines. A machine becomes discrete states (the active
// state's index and the time it was entered), a hidden signal with the transition logic, and
// signals for its outputs, its states (`hop.flight`: bool) and `hop.state`, `hop.time_in_state`.
//
// Semantics: at each step boundary the first transition of the active state whose guard holds
// (`when c`, or `after d`: time in state >= d) is taken; one transition per boundary. Outputs are
// those of the active state (the declaration's value where a state defines none), held during
// the step like every discrete block's.
#pragma once

#include "compiler/passes/lower_expression.hpp"

namespace dyson::compiler::passes {

// Phase 1: the machine's signals, so that any equation of the module can read them.
void declare_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                     Scope& scope, Diagnostics& diagnostics);
// Phase 2: guards, transitions and outputs.
void define_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                    Scope& scope, Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
