// The `main()` of every generated simulator: `dyson build` links it with the generated network
// (which defines `dyson_make_network()`), dyson_runtime and dyson_dynamics.
//
// Exit status: simulation/exit_status.hpp.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "runtime/network.hpp"
#include "runtime/simulation/exit_status.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/run_options.hpp"
#include "runtime/simulation/stop_request.hpp"

namespace dyson::runtime::simulation {
namespace {

int simulator_main(int argc, char** argv, std::string& activity) {
  activity = "building the network";
  const std::unique_ptr<Network> network = dyson_make_network();
  activity = "reading the command line";
  CLI::App app("Simulates the DND network '" + std::string(network->name()) + "'.",
               network->name());
  RunOptions options;
  add_run_options(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  activity = "running network '" + std::string(network->name()) + "'";
  install_stop_handlers();
  run_command(*network, options, std::cout);
  std::cout.flush();
  return 0;
}

}  // namespace
}  // namespace dyson::runtime::simulation

int main(int argc, char** argv) {
  namespace simulation = dyson::runtime::simulation;
  std::string activity = "starting";
  return simulation::exit_status_of(
      [&] { return simulation::simulator_main(argc, argv, activity); }, activity);
}
