// Pass 2: expands a system's instances, recursively, into one flat network with qualified
// names ("hold.force"). Instance parameters and inputs become flat parameters and signals of
// their own, so the generated code and the trace show every block's ports.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/ir/network.hpp"

namespace dyson::compiler::passes {

// Precondition: `program` was lowered without errors and `system.is_system`.
ir::Network elaborate(const ir::Module& system, Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
