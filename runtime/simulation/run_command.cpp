#include "runtime/simulation/run_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>

#include "dynamics/terrain.hpp"
#include "runtime/output/number_text.hpp"
#include "runtime/output/trace_writer.hpp"
#include "runtime/recording/recorder.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/parameter_overrides.hpp"
#include "runtime/simulation/simulator.hpp"
#include "runtime/training/training_run.hpp"

namespace dyson::runtime::simulation {
namespace {

void list_parameters(const ParameterOverrides& overrides, std::ostream& out) {
  for (const ParameterOverrides::Parameter& p : overrides.parameters()) {
    fmt::print(out, "{}={}", p.name, output::format_double(p.default_value));
    if (p.value != p.default_value)
      fmt::print(out, "  (set to {})", output::format_double(p.value));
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
  return output::format_double(*static_cast<const double*>(s.value));
}

// The recording's signals: --record-signals, else the trace's --signals, else the system's own.
std::vector<SignalInfo> recorded_signals(const Network& network, const RunOptions& options) {
  if (!options.record_signals.empty()) {
    return select_signals(network, options.record_signals, "--record-signals");
  }
  if (!options.signals.empty()) return select_signals(network, options.signals);
  return recording::system_signals(network);
}

// After a run stopped by an error or a signal: commits the trace as it stands (its rows are the
// good steps before the stop, the last good one included even when --trace-every skipped it)
// and closes the recording; says where they are, for the message.
std::string keep_outputs(output::TraceWriter* trace, recording::Recorder* recorder) {
  std::string note;
  if (trace != nullptr) {
    try {
      trace->keep_last_row();
      trace->commit();
      const std::string path = std::filesystem::absolute(trace->path()).string();
      if (trace->rows() == 0) {
        note = fmt::format("; trace '{}' kept with its header only", path);
      } else if (trace->has_iteration_column()) {
        note =
            fmt::format("; trace up to iteration {}, t = {} s kept in '{}'",
                        trace->last_iteration(), output::format_double(trace->last_time()), path);
      } else {
        note = fmt::format("; trace up to t = {} s kept in '{}'",
                           output::format_double(trace->last_time()), path);
      }
    } catch (const std::exception& e) {
      note = fmt::format("; the trace could not be kept: {}", e.what());
    }
  }
  if (recorder != nullptr) {
    try {
      recorder->close();
      if (recorder->frames() > 0) {
        note +=
            fmt::format("; recording '{}' kept ({} frames)",
                        std::filesystem::absolute(recorder->path()).string(), recorder->frames());
      }
    } catch (const std::exception& e) {
      note += fmt::format("; the recording could not be closed: {}", e.what());
    }
  }
  return note;
}

// The network's plant in its own world, or in the one --terrain names.
std::unique_ptr<plant::PlantModel> plant_for(const Network& network, const RunOptions& options) {
  const PlantDescription* plant = network.plant();
  if (options.terrain.empty()) return plant != nullptr ? plant::load_plant_model(*plant) : nullptr;
  if (plant == nullptr) {
    throw RunError(
        fmt::format("--terrain {}: network '{}' has no plant", options.terrain, network.name()));
  }
  try {
    return plant::load_plant_model(*plant, dynamics::load_terrain_file(options.terrain));
  } catch (const dynamics::TerrainError& e) {
    throw RunError(fmt::format("--terrain: {}", e.what()));
  }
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

  const SimulatorSettings settings{
      {solver::parse_solver(options.solver), options.rtol, options.atol},
      control_period_steps(options.control_dt, options.dt),
      !options.no_event_rows};
  const std::vector<SignalInfo> logged = select_signals(network, options.signals);
  Simulator simulator(network, plant_for(network, options), settings);
  // A run of several iterations traces them all, told apart by a first column `iteration`.
  const bool several = options.iterations > 1;
  std::unique_ptr<output::TraceWriter> trace;
  if (!options.trace.empty()) {
    trace = std::make_unique<output::TraceWriter>(options.trace, logged, several);
    trace->set_interval(options.trace_every);
  }
  std::unique_ptr<recording::Recorder> recorder;
  const std::vector<SignalInfo> recorded =
      options.record.empty() ? std::vector<SignalInfo>{} : recorded_signals(network, options);
  if (!options.record.empty()) {
    std::string warnings;
    recorder = std::make_unique<recording::Recorder>(
        recording::RecorderSettings{.path = options.record,
                                    .rate = options.record_rate,
                                    .training = several || !options.resume.empty(),
                                    .signals = recorded,
                                    .model_path = options.record_model,
                                    .joint_bindings = options.record_joints,
                                    .resume = !options.resume.empty()},
        network, simulator.plant(), warnings);
    if (!options.quiet) fmt::print(stderr, "{}", warnings);
  }
  std::FILE* progress = !options.quiet && ::isatty(STDERR_FILENO) != 0 ? stderr : nullptr;
  training::TrainingResult training;
  try {
    training =
        training::run_training(network, simulator, options, trace.get(), progress, recorder.get());
  } catch (...) {
    // A hint (simulator.hpp, failure_hint) goes on a line of its own, after the error.
    const std::string& hint = simulator.failure_hint();
    rethrow_with_note(keep_outputs(trace.get(), recorder.get()) +
                      (hint.empty() ? std::string() : "\nnote: " + hint));
  }
  if (trace) trace->commit();
  if (recorder) recorder->close();

  if (options.quiet) return;
  const RunResult& result = training.last;
  if (several || !options.resume.empty()) {
    fmt::print(out, "{}: {} iterations ({} failed), {} s simulated; longest iteration {} s\n",
               network.name(), training.iterations_run, training.failures,
               output::format_double(training.simulated_seconds),
               output::format_double(training.progress.best_duration));
  } else {
    fmt::print(out, "{}: simulated {} s in {} steps of {} s{}\n", network.name(),
               output::format_double(result.final_time), result.steps,
               output::format_double(options.dt),
               result.failed      ? fmt::format(" (stopped: {} became true)", options.fail_when)
               : result.succeeded ? fmt::format(" (done: {} became true)", options.succeed_when)
                                  : "");
  }
  if (!options.summary.empty()) {
    fmt::print(out, "summary: {}\n", std::filesystem::absolute(options.summary).string());
  }
  if (!options.save.empty()) {
    fmt::print(out, "checkpoint: {}\n", std::filesystem::absolute(options.save).string());
  }
  if (recorder) {
    const std::string path = std::filesystem::absolute(recorder->path()).string();
    fmt::print(out, "recording: {} ({} frames; watch it: dyson view {})\n", path,
               recorder->frames(), path);
  }
  if (trace) {
    fmt::print(out, "trace: {} ({} rows, {} columns)\n",
               std::filesystem::absolute(trace->path()).string(), trace->rows(), trace->columns());
  } else if (training.iterations_run > 0) {
    fmt::print(out, "final values at t = {} s:\n", output::format_double(result.final_time));
    for (const SignalInfo& s : logged) fmt::print(out, "  {} = {}\n", s.name, value_text(s));
  }
}

}  // namespace dyson::runtime::simulation
