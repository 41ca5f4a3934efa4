// Training runs as the thesis does them (chapter 7): a run is a sequence of iterations; an
// iteration ends when a failure signal of the network becomes true (the robot fell) or at a time
// limit (the biped is reset after 300 s of walking); between iterations the plant and the
// controller start again (Simulator::reset: initial states, discrete state, plant contacts,
// Learner::begin_iteration) while the learners keep their weights.
//
// Outputs: the iteration summary CSV (--summary), with the header
//   iteration,duration,end[,<summary signal>...]
// one row per iteration: its number (1, 2, ...; a resumed run goes on from its checkpoint), the
// simulated seconds it lasted, `failed` or `time_limit`, and the chosen signals' values at its end
// (booleans 0/1). Rows are appended and synced as iterations end. A checkpoint (--save) after
// every iteration, so a crash loses at most the iteration in progress; --resume restores the
// weights, the iteration count and the summary rows up to the checkpoint. A one-line progress
// display on a terminal.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "runtime/network.hpp"
#include "runtime/simulation/run_options.hpp"
#include "runtime/simulation/simulator.hpp"
#include "runtime/training/checkpoint.hpp"

namespace dyson::runtime::output {
class TraceWriter;
}  // namespace dyson::runtime::output

namespace dyson::runtime::recording {
class Recorder;
}

namespace dyson::runtime::training {

struct TrainingResult {
  std::int64_t iterations_run = 0;  // by this process (a resumed run counts only its own)
  std::int64_t failures = 0;        // of those
  double simulated_seconds = 0.0;   // of those, in all
  simulation::RunResult last;       // the last iteration's
  TrainingProgress progress;        // after the last iteration, as checkpointed
  // What is on disk, for the message of a run that fails: the last iteration the summary has a
  // row for and the checkpoint file holds (0: none), which a failed write leaves behind.
  std::uint64_t summarized_iteration = 0;
  std::uint64_t saved_iteration = 0;
  bool saved = false;  // whether this run, or the one it resumes, wrote the checkpoint file
};

// Runs the iterations `options` asks for on `simulator` (built for `network`, parameters bound):
// --iterations, --iteration-time (or --until), --stop-after-successes, --fail-when, --summary,
// --summary-signals, --no-learning, --save, --load, --resume. `trace`, if not null, gets every
// iteration's rows (it should have an iteration column when there are several); `recording`, if
// not null, every iteration's frames and its end. `progress`, if
// not null, gets the progress line (the caller passes stderr when it is a terminal). Throws
// RunError for a bad signal name or checkpoint, or a run that fails (its checkpoint and summary
// then stand as of the last completed iteration).
TrainingResult run_training(Network& network, simulation::Simulator& simulator,
                            const simulation::RunOptions& options, output::TraceWriter* trace,
                            std::FILE* progress, recording::Recorder* recording = nullptr);

// The progress line's text: "iteration 12: 34.5 s, best 120 s, 850 simulated s per s".
std::string progress_text(std::int64_t iteration, double duration, double best,
                          double simulated_per_wall_second);

}  // namespace dyson::runtime::training
