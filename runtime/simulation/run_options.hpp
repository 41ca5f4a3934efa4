// The options of a simulation run, defined once for both the generated simulator's command line
// and the `dyson run` subcommand, which forwards them to a built simulator as argv words.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;  // CLI11 is a heavy header; only run_options.cpp and the callers that parse include it
}

namespace dyson::runtime::simulation {

struct RunOptions {
  double until = 10.0;               // simulated seconds
  double dt = 1e-3;                  // step and logging interval, seconds
  std::vector<std::string> set;      // "NAME=VALUE" parameter overrides
  std::string trace;                 // CSV output path; empty: no trace, print final values
  std::int64_t trace_every = 1;      // log every N-th step (and each iteration's first)
  std::vector<std::string> signals;  // signals to log; empty: all
  // Recording for the viewer (runtime/recording, docs/viewer.md): its path, frames per simulated
  // second, and the signals stored with the frames (empty: --signals, or the system's own).
  std::string record;
  double record_rate = 60.0;
  std::vector<std::string> record_signals;
  // For a plant written in DND: a URDF to draw, its 1-DOF joints posed by "JOINT=SIGNAL".
  std::string record_model;
  std::vector<std::string> record_joints;
  // A world (terrain JSON, docs/dynamics.md) in place of the one the plant declares: the same
  // controller on another course.
  std::string terrain;
  bool list_signals = false;
  bool list_parameters = false;
  bool quiet = false;

  // Solver (solver/integrator.hpp): rk4, euler (semi-implicit), cvode-bdf, cvode-adams; CVODE's
  // tolerances; the discrete blocks' sample period (0: every step of --dt).
  std::string solver = "rk4";
  double rtol = 1e-6;
  double atol = 1e-9;
  double control_dt = 0.0;
  // CVODE only: the trace gets no row at the events located between grid times.
  bool no_event_rows = false;

  // Training runs (training/training_run.hpp): a run is `iterations` iterations (the total,
  // counting those a resumed checkpoint already did), each ending as failed when the boolean
  // signal `fail_when` is true, as succeeded when `succeed_when` is (the course is done), or after
  // `iteration_time` seconds (0: --until); stop_after_successes > 0 stops earlier, once that many
  // iterations in a row did not fail.
  std::int64_t iterations = 1;
  double iteration_time = 0.0;
  std::int64_t stop_after_successes = 0;
  std::string fail_when;
  std::string succeed_when;
  std::string summary;                       // iteration summary CSV path
  std::vector<std::string> summary_signals;  // final values to add to the summary
  bool no_learning = false;                  // learners only recall (ablation)

  // Checkpoints (training/checkpoint.hpp): weights saved after every iteration and at the end;
  // loaded before the first iteration; resume also continues the iteration count and the summary.
  std::string save;
  std::string load;
  std::string resume;

  bool operator==(const RunOptions&) const = default;
};

// Adds --until, --dt, --set (repeatable), --trace, --signals (comma-separated, repeatable),
// --list-signals, --list-parameters, --quiet; --solver, --rtol, --atol, --control-dt;
// --iterations, --iteration-time, --stop-after-successes, --fail-when, --summary,
// --summary-signals, --no-learning; --save, --load, --resume to `app`, bound to `options`.
void add_run_options(CLI::App& app, RunOptions& options);

// Throws RunError unless dt > 0, until >= 0, both finite; the solver is known; rtol, atol > 0;
// control_dt >= 0; iterations >= 1; iteration_time >= 0; --summary-signals only with --summary;
// no empty value in a list option (--set, --signals, ...); --load and --resume not both.
void validate(const RunOptions& options);

// The argv words that make `add_run_options` reproduce `options` exactly (doubles in their
// shortest round-trip form).
std::vector<std::string> to_arguments(const RunOptions& options);

}  // namespace dyson::runtime::simulation
