// The `main()` of every generated simulator: `dyson build` links it with the generated network
// (which defines `dyson_make_network()`), dyson_runtime and dyson_dynamics.
//
// Exit status: 0 for a run that ended, 1 for a user's error (`error: ...`), 2 for an internal
// error (a bug in Dyson: any other exception; none escapes main), 128 + the signal for a run
// stopped by SIGINT (130) or SIGTERM (143), as a shell reports a process killed by it.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include "runtime/network.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/run_options.hpp"
#include "runtime/simulation/stop_request.hpp"

#include "dynamics/model_error.hpp"

namespace dyson::runtime::simulation {
namespace {

// Error output with stdio only: it cannot throw (fmt::print throws when stderr is closed), so a
// message printed in a handler never becomes an exception escaping main.
void print_line(std::string_view prefix, std::string_view text) {
  std::fwrite(prefix.data(), 1, prefix.size(), stderr);
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fputc('\n', stderr);
}

// One "error: " per line, so that a message listing several problems reads as several errors;
// a line that is a note (run_command's hint after a state that blew up) is printed as it is.
void print_error(std::string_view message) {
  while (true) {
    const std::size_t newline = message.find('\n');
    const std::string_view line = message.substr(0, newline);
    print_line(line.starts_with("note: ") ? "" : "error: ", line);
    if (newline == std::string_view::npos) break;
    message.remove_prefix(newline + 1);
  }
}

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
  try {
    return simulation::simulator_main(argc, argv, activity);
  } catch (const dyson::runtime::RunStopped& e) {
    std::cout.flush();
    simulation::print_error(e.what());
    return 128 + e.signal();
  } catch (const dyson::runtime::RunError& e) {
    std::cout.flush();
    simulation::print_error(e.what());
    return 1;
  } catch (const dyson::dynamics::ModelError& e) {
    // Its message already reads "<source>: error: ...".
    simulation::print_line("", e.what());
    return 1;
  } catch (const std::exception& e) {
    simulation::print_line("internal error while " + activity + ": ", e.what());
    return 2;
  } catch (...) {
    simulation::print_line("internal error while " + activity + ": ", "an unknown exception");
    return 2;
  }
}
