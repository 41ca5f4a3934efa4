// Pass 3: orders a flat network's signals so that each is computed after every signal it reads,
// and reports instantaneous (algebraic) loops, naming every block on the cycle in order.
// Integrator outputs (continuous states) read nothing in the current evaluation, so they break
// loops, as in any block-diagram language.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/network.hpp"

namespace dyson::compiler::passes {

// Sets network.evaluation_order. Returns false (after reporting) if there is a loop.
bool schedule(ir::Network& network, Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
