// Internal to passes/lower: state machines. A machine becomes discrete states (the active
// state's index and the time it was entered), a hidden signal with the transition logic, and
// signals for its outputs, its states (`hop.flight`: bool) and `hop.state`, `hop.time_in_state`.
//
// Semantics: at each step boundary the first transition of the active state whose guard holds
// (`when c`, or `after d`: time in state >= d) is taken; one transition per boundary. Outputs are
// those of the active state (the declaration's value where a state defines none), held during
// the step like every discrete block's.
//
// Hierarchy: a machine declared inside a state of another (`state walk { machine gait initial
// left { ... } ... }`) runs only while that state is active: its transitions are taken only then,
// it holds its state while the parent is elsewhere, and it restarts at its initial state (entry
// action included) whenever the parent enters that state. Its signals are named like any
// machine's (`gait.state`, `gait.left`), unique in the module.
#pragma once

#include "compiler/passes/lower_expression.hpp"

#include <vector>

namespace dyson::compiler::passes {

// Where a nested machine lives: the machine and the index of the state it is declared in.
struct MachineParent {
  const ast::Machine* machine = nullptr;
  int state = -1;
};

struct MachineInHierarchy {
  const ast::Machine* syntax = nullptr;
  MachineParent parent;  // machine == nullptr at the top
};

// `top` and, depth first in source order, every machine nested in its states.
std::vector<MachineInHierarchy> machine_hierarchy(const ast::Machine& top);

// Phase 1: the machine's signals, so that any equation of the module can read them.
void declare_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                     Scope& scope, Diagnostics& diagnostics);
// Phase 2: guards, transitions and outputs. `parent` for a nested machine (declared already).
void define_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                    Scope& scope, Diagnostics& diagnostics, const MachineParent& parent = {});

}  // namespace dyson::compiler::passes
