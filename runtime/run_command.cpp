#include "runtime/run_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <filesystem>
#include <memory>
#include <ostream>

#include "runtime/number_text.hpp"
#include "runtime/parameter_overrides.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulator.hpp"
#include "runtime/trace_writer.hpp"

namespace dyson::runtime {
namespace {

void list_parameters(const ParameterOverrides& overrides, std::ostream& out) {
  for (const ParameterOverrides::Parameter& p : overrides.parameters()) {
    fmt::print(out, "{}={}", p.name, format_double(p.default_value));
    if (p.value != p.default_value) fmt::print(out, "  (set to {})", format_double(p.value));
    out << '\n';
  }
}

void list_signals(const Network& network, std::ostream& out) {
  for (const SignalInfo& s : network.signals()) {
    fmt::print(out, "{}  {}  {}\n", s.name, s.type == SignalType::real ? "real" : "bool",
               s.location);
  }
}

std::string value_text(const SignalInfo& s) {
  if (s.type == SignalType::boolean) return *static_cast<const bool*>(s.value) ? "1" : "0";
  return format_double(*static_cast<const double*>(s.value));
}

}  // namespace

void run_command(Network& network, const RunOptions& options, std::ostream& out) {
  validate(options);
  ParameterOverrides overrides(options.set);
  network.bind_parameters(overrides);
  if (options.list_parameters) list_parameters(overrides, out);
  overrides.check_all_used();
  if (options.list_signals) list_signals(network, out);
  if (options.list_parameters || options.list_signals) return;

  const StepGrid grid = make_step_grid(options.until, options.dt);
  const std::vector<SignalInfo> logged = select_signals(network, options.signals);
  Simulator simulator(network);
  std::unique_ptr<TraceWriter> trace;
  if (!options.trace.empty()) trace = std::make_unique<TraceWriter>(options.trace, logged);
  const RunResult result = simulator.run(grid, logged, trace.get());
  if (trace) trace->commit();

  if (options.quiet) return;
  fmt::print(out, "{}: simulated {} s in {} steps of {} s\n", network.name(),
             format_double(result.final_time), result.steps, format_double(grid.dt));
  if (trace) {
    fmt::print(out, "trace: {} ({} rows, {} columns)\n",
               std::filesystem::absolute(trace->path()).string(), trace->rows(), trace->columns());
  } else {
    fmt::print(out, "final values at t = {} s:\n", format_double(result.final_time));
    for (const SignalInfo& s : logged) fmt::print(out, "  {} = {}\n", s.name, value_text(s));
  }
}

}  // namespace dyson::runtime
