// `dyson run` in process (the default; `--aot` builds a simulator executable instead): the
// network compiled by the JIT (compiler/jit/) and run exactly as its simulator would run it,
// with the same output, messages and exit status (runtime/simulation/exit_status.hpp).
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>

#include "compiler/ir/network.hpp"
#include "runtime/network.hpp"
#include "runtime/simulation/run_options.hpp"

namespace dyson::cli {

// The network compiled by the JIT, its code cached (compiler::cache_directory()/jit); null when
// the JIT refused it: a bug in Dyson, reported on `err`.
std::unique_ptr<runtime::Network> jit_compile(const compiler::ir::Network& network,
                                              std::ostream& err);

// The run's exit status, or nullopt when the JIT refused the network: that is a bug in Dyson,
// reported on `err` (`dyson run` then builds the simulator ahead of time, as `--aot` would).
std::optional<int> run_jit(const compiler::ir::Network& network,
                           const runtime::simulation::RunOptions& options, std::ostream& err);

}  // namespace dyson::cli
