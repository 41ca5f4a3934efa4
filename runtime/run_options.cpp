#include "runtime/run_options.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <cmath>

#include "runtime/number_text.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime {

void add_run_options(CLI::App& app, RunOptions& options) {
  app.add_option("--until", options.until, "Simulated time in seconds")
      ->capture_default_str()
      ->type_name("SECONDS");
  app.add_option("--dt", options.dt, "Integration step and logging interval in seconds")
      ->capture_default_str()
      ->type_name("SECONDS");
  app.add_option("--set", options.set, "Override a parameter (repeatable)")
      ->type_name("NAME=VALUE")
      ->take_all();
  app.add_option("--trace", options.trace, "Write the logged signals to this CSV file")
      ->type_name("OUT.csv");
  app.add_option("--signals", options.signals, "Signals to log (default: all)")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->take_all();
  app.add_flag("--list-signals", options.list_signals, "List the network's signals and exit");
  app.add_flag("--list-parameters", options.list_parameters,
               "List the parameters with their values and exit");
  app.add_flag("--quiet", options.quiet, "Print no summary");
}

void validate(const RunOptions& options) {
  if (!std::isfinite(options.dt) || options.dt <= 0.0) {
    throw RunError(
        fmt::format("--dt {}: the step must be a positive number of seconds", options.dt));
  }
  if (!std::isfinite(options.until) || options.until < 0.0) {
    throw RunError(fmt::format("--until {}: the end time must be a non-negative number of seconds",
                               options.until));
  }
}

std::vector<std::string> to_arguments(const RunOptions& options) {
  // "--name=value" words, so that a value starting with '-' (a path, a negative number) is never
  // taken for an option.
  std::vector<std::string> words = {"--until=" + format_double(options.until),
                                    "--dt=" + format_double(options.dt)};
  for (const std::string& assignment : options.set) words.push_back("--set=" + assignment);
  if (!options.trace.empty()) words.push_back("--trace=" + options.trace);
  for (const std::string& signal : options.signals) words.push_back("--signals=" + signal);
  if (options.list_signals) words.push_back("--list-signals");
  if (options.list_parameters) words.push_back("--list-parameters");
  if (options.quiet) words.push_back("--quiet");
  return words;
}

}  // namespace dyson::runtime
