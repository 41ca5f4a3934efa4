// The `main()` of every generated simulator: `dyson build` links it with the generated network
// (which defines `dyson_make_network()`), dyson_runtime and dyson_dynamics.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string_view>

#include "runtime/network.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/run_options.hpp"

#include "dynamics/model_error.hpp"

namespace dyson::runtime::simulation {
namespace {

// One "error: " per line, so that a message listing several problems reads as several errors.
void print_error(std::string_view message) {
  while (true) {
    const std::size_t newline = message.find('\n');
    fmt::print(stderr, "error: {}\n", message.substr(0, newline));
    if (newline == std::string_view::npos) break;
    message.remove_prefix(newline + 1);
  }
}

}  // namespace
}  // namespace dyson::runtime::simulation

int main(int argc, char** argv) {
  try {
    const std::unique_ptr<dyson::runtime::Network> network = dyson_make_network();
    CLI::App app(fmt::format("Simulates the DND network '{}'.", network->name()), network->name());
    dyson::runtime::simulation::RunOptions options;
    dyson::runtime::simulation::add_run_options(app, options);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    dyson::runtime::simulation::run_command(*network, options, std::cout);
    std::cout.flush();
    return 0;
  } catch (const dyson::runtime::RunError& e) {
    dyson::runtime::simulation::print_error(e.what());
    return 1;
  } catch (const dyson::dynamics::ModelError& e) {
    // Its message already reads "<source>: error: ...".
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 2;
  } catch (...) {
    fmt::print(stderr, "internal error: unknown exception\n");
    return 2;
  }
}
