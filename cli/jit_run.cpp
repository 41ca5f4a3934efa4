#include "cli/jit_run.hpp"

#include <iostream>
#include <string>

#include "compiler/driver/cache_directory.hpp"
#include "compiler/jit/jit_engine.hpp"
#include "compiler/jit/jit_network.hpp"
#include "runtime/simulation/exit_status.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/stop_request.hpp"

namespace dyson::cli {

std::unique_ptr<runtime::Network> jit_compile(const compiler::ir::Network& network,
                                              std::ostream& err) {
  try {
    return compiler::jit::make_jit_network(network, {compiler::cache_directory()});
  } catch (const compiler::jit::JitError& e) {
    err << "dyson: internal error: the JIT refused system '" << network.name << "' ("
        << network.location.line_string() << "): " << e.what()
        << "\nPlease report this as a bug in Dyson.\n";
    return nullptr;
  }
}

std::optional<int> run_jit(const compiler::ir::Network& network,
                           const runtime::simulation::RunOptions& options, std::ostream& err) {
  const std::unique_ptr<runtime::Network> compiled = jit_compile(network, err);
  if (!compiled) return std::nullopt;
  const std::string activity = "running network '" + network.name + "'";
  return runtime::simulation::exit_status_of(
      [&] {
        runtime::simulation::install_stop_handlers();
        runtime::simulation::run_command(*compiled, options, std::cout);
        std::cout.flush();
        return 0;
      },
      activity);
}

}  // namespace dyson::cli
