#include "runtime/simulation/run_options.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <utility>

#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"
#include "runtime/solver/integrator.hpp"

namespace dyson::runtime::simulation {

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
  app.add_option("--trace-every", options.trace_every,
                 "Log every N-th step of --dt (and each iteration's first)")
      ->capture_default_str()
      ->type_name("N");
  app.add_option("--signals", options.signals, "Signals to log (default: all)")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->take_all();
  app.add_option("--record", options.record,
                 "Write a recording for `dyson view` and `dyson movie` to this file")
      ->type_name("OUT.dysonrec");
  app.add_option("--record-rate", options.record_rate,
                 "Recording frames per second of simulated time, whatever --dt is")
      ->capture_default_str()
      ->type_name("HZ");
  app.add_option("--record-signals", options.record_signals,
                 "Signals the recording stores (default: --signals, else the system's own)")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->take_all();
  app.add_option("--record-model", options.record_model,
                 "For a plant written in DND: a URDF the recording draws, posed by --record-joint")
      ->type_name("MODEL.urdf");
  app.add_option("--record-joint", options.record_joints,
                 "Pose a joint of --record-model from a signal (repeatable)")
      ->type_name("JOINT=SIGNAL")
      ->take_all();
  app.add_option("--terrain", options.terrain,
                 "A terrain file (ground constants, ramps) in place of the plant's own")
      ->type_name("WORLD.json");
  app.add_flag("--list-signals", options.list_signals, "List the network's signals and exit");
  app.add_flag("--list-parameters", options.list_parameters,
               "List the parameters with their values and exit");
  app.add_flag("--quiet", options.quiet, "Print no summary");

  app.add_option("--solver", options.solver,
                 "Integrator: rk4, euler (semi-implicit), cvode-bdf or cvode-adams")
      ->capture_default_str()
      ->type_name("NAME");
  app.add_option("--rtol", options.rtol, "CVODE relative tolerance")->capture_default_str();
  app.add_option("--atol", options.atol, "CVODE absolute tolerance")->capture_default_str();
  app.add_option("--control-dt", options.control_dt,
                 "Sample period of the discrete blocks, a multiple of --dt (0: every step)")
      ->capture_default_str()
      ->type_name("SECONDS");
  app.add_flag("--no-event-rows", options.no_event_rows,
               "CVODE: no trace row at the events located between grid times");

  app.add_option("--iterations", options.iterations,
                 "Training iterations in all (a resumed run counts those already done)")
      ->capture_default_str()
      ->type_name("N");
  app.add_option("--iteration-time", options.iteration_time,
                 "Time limit of one iteration in seconds (0: --until)")
      ->capture_default_str()
      ->type_name("SECONDS");
  app.add_option("--stop-after-successes", options.stop_after_successes,
                 "Stop once this many iterations in a row did not fail (0: never)")
      ->capture_default_str()
      ->type_name("K");
  app.add_option("--fail-when", options.fail_when,
                 "Boolean signal that ends an iteration as failed (the robot fell)")
      ->type_name("SIGNAL");
  app.add_option("--succeed-when", options.succeed_when,
                 "Boolean signal that ends an iteration as succeeded (the task is done)")
      ->type_name("SIGNAL");
  app.add_option("--summary", options.summary, "Write one CSV row per iteration to this file")
      ->type_name("OUT.csv");
  app.add_option("--summary-signals", options.summary_signals,
                 "Signals whose final values the summary adds")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->take_all();
  app.add_flag("--no-learning", options.no_learning, "Learners only recall (for ablations)");

  app.add_option("--save", options.save,
                 "Save the learned weights here after every iteration and at the end")
      ->type_name("FILE");
  app.add_option("--load", options.load, "Load learned weights before the first iteration")
      ->type_name("FILE");
  app.add_option("--resume", options.resume,
                 "Load weights and continue the iteration count and the summary of a checkpoint")
      ->type_name("FILE");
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
  static_cast<void>(solver::parse_solver(options.solver));
  if (!(options.rtol > 0.0) || !std::isfinite(options.rtol) || !(options.atol > 0.0) ||
      !std::isfinite(options.atol)) {
    throw RunError(fmt::format("--rtol {} --atol {}: the tolerances must be positive numbers",
                               options.rtol, options.atol));
  }
  if (!std::isfinite(options.control_dt) || options.control_dt < 0.0) {
    throw RunError(
        fmt::format("--control-dt {}: the control period must be a non-negative number "
                    "of seconds",
                    options.control_dt));
  }
  if (options.iterations < 1) {
    throw RunError(fmt::format("--iterations {}: at least one", options.iterations));
  }
  if (!std::isfinite(options.iteration_time) || options.iteration_time < 0.0) {
    throw RunError(
        fmt::format("--iteration-time {}: the time limit must be a non-negative number of seconds",
                    options.iteration_time));
  }
  if (options.trace_every < 1) {
    throw RunError(fmt::format("--trace-every {}: at least 1 (every step)", options.trace_every));
  }
  if (options.stop_after_successes < 0) {
    throw RunError(fmt::format("--stop-after-successes {}: must not be negative",
                               options.stop_after_successes));
  }
  if (!options.summary_signals.empty() && options.summary.empty()) {
    throw RunError("--summary-signals needs --summary");
  }
  if (!(options.record_rate > 0.0) || !std::isfinite(options.record_rate) ||
      options.record_rate > 1e6) {
    throw RunError(
        fmt::format("--record-rate {}: frames per simulated second, a positive number up to 1e6",
                    options.record_rate));
  }
  if (options.record.empty() && (!options.record_signals.empty() || !options.record_model.empty() ||
                                 !options.record_joints.empty())) {
    throw RunError("--record-signals, --record-model and --record-joint need --record");
  }
  // An empty value would not survive to_arguments(): CLI11 reads "--set=" as no value and takes
  // the next word instead, so `dyson run` would hand its simulator other options.
  for (const auto& [name, values] :
       {std::pair{"--set", &options.set}, std::pair{"--signals", &options.signals},
        std::pair{"--record-signals", &options.record_signals},
        std::pair{"--record-joint", &options.record_joints},
        std::pair{"--summary-signals", &options.summary_signals}}) {
    if (std::find(values->begin(), values->end(), "") != values->end()) {
      throw RunError(fmt::format("{}: an empty value (each names something)", name));
    }
  }
  if (!options.load.empty() && !options.resume.empty()) {
    throw RunError("--load and --resume exclude each other (--resume also loads the weights)");
  }
}

std::vector<std::string> to_arguments(const RunOptions& options) {
  // "--name=value" words, so that a value starting with '-' (a path, a negative number) is never
  // taken for an option.
  std::vector<std::string> words = {"--until=" + output::format_double(options.until),
                                    "--dt=" + output::format_double(options.dt)};
  for (const std::string& assignment : options.set) words.push_back("--set=" + assignment);
  if (!options.trace.empty()) words.push_back("--trace=" + options.trace);
  if (options.trace_every != 1) {
    words.push_back("--trace-every=" + std::to_string(options.trace_every));
  }
  for (const std::string& signal : options.signals) words.push_back("--signals=" + signal);
  if (!options.record.empty()) words.push_back("--record=" + options.record);
  const RunOptions defaults;
  if (options.record_rate != defaults.record_rate) {
    words.push_back("--record-rate=" + output::format_double(options.record_rate));
  }
  for (const std::string& signal : options.record_signals) {
    words.push_back("--record-signals=" + signal);
  }
  if (!options.record_model.empty()) words.push_back("--record-model=" + options.record_model);
  for (const std::string& joint : options.record_joints) {
    words.push_back("--record-joint=" + joint);
  }
  if (!options.terrain.empty()) words.push_back("--terrain=" + options.terrain);
  if (options.list_signals) words.push_back("--list-signals");
  if (options.list_parameters) words.push_back("--list-parameters");
  if (options.quiet) words.push_back("--quiet");
  if (options.solver != defaults.solver) words.push_back("--solver=" + options.solver);
  if (options.rtol != defaults.rtol)
    words.push_back("--rtol=" + output::format_double(options.rtol));
  if (options.atol != defaults.atol)
    words.push_back("--atol=" + output::format_double(options.atol));
  if (options.control_dt != defaults.control_dt) {
    words.push_back("--control-dt=" + output::format_double(options.control_dt));
  }
  if (options.no_event_rows) words.push_back("--no-event-rows");
  if (options.iterations != defaults.iterations) {
    words.push_back("--iterations=" + std::to_string(options.iterations));
  }
  if (options.iteration_time != defaults.iteration_time) {
    words.push_back("--iteration-time=" + output::format_double(options.iteration_time));
  }
  if (options.stop_after_successes != defaults.stop_after_successes) {
    words.push_back("--stop-after-successes=" + std::to_string(options.stop_after_successes));
  }
  if (!options.fail_when.empty()) words.push_back("--fail-when=" + options.fail_when);
  if (!options.succeed_when.empty()) words.push_back("--succeed-when=" + options.succeed_when);
  if (!options.summary.empty()) words.push_back("--summary=" + options.summary);
  for (const std::string& signal : options.summary_signals) {
    words.push_back("--summary-signals=" + signal);
  }
  if (options.no_learning) words.push_back("--no-learning");
  if (!options.save.empty()) words.push_back("--save=" + options.save);
  if (!options.load.empty()) words.push_back("--load=" + options.load);
  if (!options.resume.empty()) words.push_back("--resume=" + options.resume);
  return words;
}

}  // namespace dyson::runtime::simulation
