// Pass 2: expands a system's instances, recursively (kInstanceDepthLimit deep at most), into one
// flat network with qualified names ("hold.force"). Instance parameters and inputs become flat
// parameters and signals of their own, so the generated code and the trace show every block's
// ports.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/ir/network.hpp"

#include <cstddef>

namespace dyson::compiler::passes {

// Documented limits (docs/language.md, Limits), each a located error: instances within
// instances at most this deep, so that the expansion's recursion is bounded ...
inline constexpr int kInstanceDepthLimit = 256;
// ... and at most this many blocks (parameters, signals, states, FOX units, machines,
// instances) and expression terms in the flat network, so that a few lines instantiating big
// modules many times over (each instance copies its module) cannot exhaust the machine's memory.
inline constexpr std::size_t kNetworkBlockLimit = 1'000'000;
inline constexpr std::size_t kNetworkTermLimit = 16'000'000;

// Precondition: `program` was lowered without errors and `system.is_system`.
ir::Network elaborate(const ir::Module& system, Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
