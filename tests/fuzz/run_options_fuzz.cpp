// Fuzz target: any bytes as a simulator's command line (the words split at NUL and newline
// bytes), through what a simulator and `dyson run` do with it before running: CLI11 parses it
// with add_run_options(), validate() checks it, `--set` becomes ParameterOverrides bound to a
// network with parameters, the step grids, control period and logged signals are worked out,
// and to_arguments() (which `dyson run` forwards to the simulator) must parse back to the same
// options. A user error must be a CLI::ParseError (CLI11's message) or a RunError; a crash, any
// other exception, or a round trip that changes the options is a finding.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/run_error.hpp"
#include "runtime/simulation/parameter_overrides.hpp"
#include "runtime/simulation/run_options.hpp"
#include "runtime/simulation/simulator.hpp"
#include "runtime/solver/integrator.hpp"
#include "tests/runtime/test_networks.hpp"

namespace {

namespace simulation = dyson::runtime::simulation;

simulation::RunOptions parse(std::vector<std::string> words) {
  CLI::App app("Simulates the DND network 'oscillator'.", "oscillator");
  simulation::RunOptions options;
  simulation::add_run_options(app, options);
  std::reverse(words.begin(), words.end());  // CLI11 takes a vector's words last first
  app.parse(words);
  return options;
}

// What a simulator checks and works out from its options after validate(), before it runs.
void check(const simulation::RunOptions& options) {
  dyson::runtime::testing::HarmonicOscillator network;
  simulation::ParameterOverrides overrides(options.set);
  network.bind_parameters(overrides);
  overrides.check_all_used();
  (void)simulation::make_step_grid(options.until, options.dt);
  (void)simulation::make_step_grid(
      options.iteration_time > 0.0 ? options.iteration_time : options.until, options.dt);
  (void)simulation::control_period_steps(options.control_dt, options.dt);
  (void)dyson::runtime::solver::parse_solver(options.solver);
  (void)simulation::select_signals(network, options.signals);
  (void)simulation::select_signals(network, options.record_signals, "--record-signals");
  (void)simulation::select_signals(network, options.summary_signals, "--summary-signals");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words(1);
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      words.emplace_back();
    } else {
      words.back() += c;
    }
  }
  if (words.back().empty()) words.pop_back();
  simulation::RunOptions options;
  try {
    options = parse(words);
  } catch (const CLI::ParseError&) {
    return 0;  // the simulator prints CLI11's message (app.exit)
  }
  try {
    simulation::validate(options);
    // `dyson run` validates, then hands to_arguments() to the simulator, which must see the same.
    if (!(parse(simulation::to_arguments(options)) == options)) {
      std::fprintf(stderr, "run_options_fuzz: to_arguments() does not parse back the same\n");
      std::abort();
    }
    check(options);
  } catch (const dyson::runtime::RunError&) {
  }
  return 0;
}
