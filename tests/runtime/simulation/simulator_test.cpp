#include "runtime/simulation/simulator.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/output/number_text.hpp"
#include "runtime/output/trace_writer.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/stop_request.hpp"
#include "tests/runtime/allocation_counter.hpp"
#include "tests/runtime/run_support.hpp"
#include "tests/runtime/scratch_directory.hpp"
#include "tests/runtime/test_networks.hpp"

namespace dyson::runtime::simulation {
namespace {

using testing::run_error_of;

using testing::ClockWithFlag;
using testing::HarmonicOscillator;
using testing::NanAfterQuarterSecond;
using testing::PassivePlantNetwork;
using testing::read_text;
using testing::ScratchDirectory;
using testing::SpringPlant;

// The trace as numbers, row by row (booleans as 0 and 1).
std::vector<std::vector<double>> read_trace(const std::string& path,
                                            std::string* header = nullptr) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  if (header != nullptr) *header = line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) {
      row.push_back(output::parse_finite_double(field).value());
    }
    rows.push_back(row);
  }
  return rows;
}

// A clock that sends itself a stop request (as SIGTERM's handler does) once it is evaluated at
// `when` or later.
class StopsItselfAt final : public testing::PlantlessNetwork {
 public:
  explicit StopsItselfAt(double when) : when_(when) {}
  const char* name() const override { return "stopping"; }
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
  void evaluate(double t, const double* x, PlantIO&) override {
    clock_ = x[0];
    if (t >= when_) request_stop(SIGTERM);
  }
  void derivatives(double* dxdt) const override { dxdt[0] = 1.0; }
  std::span<const SignalInfo> signals() const override { return signals_; }

 private:
  double when_;
  double clock_ = 0.0;
  std::array<const char*, 1> state_names_{"clock"};
  std::array<SignalInfo, 1> signals_{{{"clock", SignalType::real, &clock_, "stop.dnd:2"}}};
};

// The grid's last time is `until` exactly, also when until is not a multiple of dt.
TEST(StepGrid, LastTimeIsUntilExactly) {
  const StepGrid whole = make_step_grid(10.0, 1e-3);
  EXPECT_EQ(whole.steps, 10000);
  EXPECT_EQ(whole.time(10000), 10.0);
  EXPECT_EQ(whole.time(5000), 5000 * 1e-3);
  const StepGrid ragged = make_step_grid(1.0, 0.3);
  EXPECT_EQ(ragged.steps, 4);
  EXPECT_EQ(ragged.time(3), 3 * 0.3);
  EXPECT_EQ(ragged.time(4), 1.0);
  EXPECT_EQ(make_step_grid(0.0, 1e-3).steps, 0);
  EXPECT_THROW(make_step_grid(1e10, 1e-10), RunError);
}

// The oscillator x'' = -x traced at dt = 1e-3 over 10 s follows cos(t) to 1e-9 at every row.
TEST(Simulator, OscillatorTraceMatchesCosine) {
  ScratchDirectory dir;
  HarmonicOscillator network;
  RunOptions options;
  options.trace = dir.file("out.csv");
  options.quiet = true;
  std::ostringstream out;
  run_command(network, options, out);
  EXPECT_EQ(out.str(), "");
  std::string header;
  const auto rows = read_trace(options.trace, &header);
  EXPECT_EQ(header, "time,x,v,spring.a");
  ASSERT_EQ(rows.size(), 10001u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = rows[k][0];
    ASSERT_NEAR(rows[k][1], std::cos(t), 1e-9) << "t = " << t;
    ASSERT_NEAR(rows[k][2], -std::sin(t), 1e-9) << "t = " << t;
  }
  EXPECT_EQ(rows.back()[0], 10.0);
}

// Two runs with identical inputs write byte-identical traces.
TEST(Simulator, IdenticalRunsGiveByteIdenticalTraces) {
  ScratchDirectory dir;
  RunOptions options;
  options.until = 3.0;
  options.set = {"spring.omega=2.5"};
  options.quiet = true;
  std::string traces[2];
  for (int i = 0; i < 2; ++i) {
    HarmonicOscillator network;
    options.trace = dir.file("run" + std::to_string(i) + ".csv");
    std::ostringstream out;
    run_command(network, options, out);
    traces[i] = read_text(options.trace);
  }
  EXPECT_GT(traces[0].size(), 1000u);
  EXPECT_EQ(traces[0], traces[1]);
}

// Under CVODE the trace gets a row at each located impact, between the grid's rows, showing the
// ball there (h = 0) before update() reflects it; --no-event-rows leaves them out.
TEST(Simulator, EventRowsAtLocatedImpacts) {
  ScratchDirectory dir;
  for (const bool event_rows : {true, false}) {
    testing::BouncingBall ball;
    RunOptions options;
    options.until = 1.5;
    options.dt = 0.01;
    options.solver = "cvode-bdf";
    options.rtol = 1e-10;
    options.atol = 1e-12;
    options.no_event_rows = !event_rows;
    options.quiet = true;
    options.trace = dir.file(event_rows ? "rows.csv" : "grid.csv");
    std::ostringstream out;
    run_command(ball, options, out);
    const auto rows = read_trace(options.trace);
    std::vector<double> off_grid;
    for (const auto& row : rows) {
      if (std::abs(row[0] * 100 - std::round(row[0] * 100)) > 1e-6) off_grid.push_back(row[0]);
    }
    if (!event_rows) {
      EXPECT_EQ(rows.size(), 151u);
      EXPECT_TRUE(off_grid.empty());
      continue;
    }
    // Each impact's row, and perhaps one an instant later: the reflected ball rising through
    // h = 0 from the rounding below it.
    EXPECT_EQ(rows.size(), 151u + off_grid.size());
    std::vector<int> rows_per_impact(2, 0);
    for (const double t : off_grid) {
      const std::size_t k = t < 1.0 ? 0 : 1;
      EXPECT_NEAR(t, testing::BouncingBall::impact_time(k), 1e-9) << "t = " << t;
      ++rows_per_impact[k];
    }
    EXPECT_GE(rows_per_impact[0], 1);
    EXPECT_GE(rows_per_impact[1], 1);
  }
}

// The recorder is told the state at each located event too (it chooses its frames itself).
TEST(Simulator, RecorderIsToldTheStateAtEvents) {
  struct Times final : StateRecorder {
    std::vector<double> times;
    void record(double t, std::span<const double>) override { times.push_back(t); }
  } recorder;
  recorder.times.reserve(1000);
  testing::BouncingBall ball;
  Simulator simulator(ball, nullptr, {{solver::SolverKind::cvode_adams, 1e-10, 1e-12}, 1});
  simulator.run(make_step_grid(0.5, 0.01), nullptr, {}, nullptr, &recorder);
  // 51 grid instants and the first impact, at 0.4515 s.
  ASSERT_GE(recorder.times.size(), 52u);
  EXPECT_TRUE(std::is_sorted(recorder.times.begin(), recorder.times.end()));
  const double impact = testing::BouncingBall::impact_time(0);
  EXPECT_TRUE(std::any_of(recorder.times.begin(), recorder.times.end(),
                          [&](double t) { return std::abs(t - impact) < 1e-9; }));
}

// --signals selects and orders the columns; booleans are logged as 0/1 and switch when expected.
TEST(Simulator, SelectedSignalsWithBooleanColumn) {
  ScratchDirectory dir;
  ClockWithFlag network(0.5);
  RunOptions options;
  options.until = 1.0;
  options.dt = 0.125;
  options.signals = {"late", "clock"};
  options.trace = dir.file("out.csv");
  options.quiet = true;
  std::ostringstream out;
  run_command(network, options, out);
  std::string header;
  const auto rows = read_trace(options.trace, &header);
  EXPECT_EQ(header, "time,late,clock");
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& row : rows) {
    EXPECT_EQ(row[1], row[0] > 0.5 ? 1.0 : 0.0) << "t = " << row[0];
    EXPECT_NEAR(row[2], row[0], 1e-15);  // clock' = 1 integrates exactly
  }
}

// An unknown --signals name is a RunError that suggests the nearest signal.
TEST(Simulator, UnknownSignalSuggestsNearest) {
  HarmonicOscillator network;
  RunOptions options;
  options.signals = {"x", "spring.b"};
  EXPECT_NE(
      run_error_of(network, options).find("unknown signal 'spring.b'; did you mean 'spring.a'?"),
      std::string::npos);
}

// A NaN derivative stops the run with the state's name and the time; the trace is kept under its
// name with every good step's row (whole rows, no partial file), and the message says where.
TEST(Simulator, NanDerivativeStopsRunNamingStateAndTime) {
  ScratchDirectory dir;
  NanAfterQuarterSecond network;
  RunOptions options;
  options.dt = 0.1;
  options.trace = dir.file("out.csv");
  // The step from 0.2 to 0.3 evaluates at 0.25: the state is first NaN at t = 0.30000000000000004.
  EXPECT_EQ(run_error_of(network, options),
            "state 'integrator.y' is NaN at t = " + output::format_double(3 * 0.1) +
                " s; trace up to t = 0.2 s kept in '" + options.trace + "'");
  EXPECT_EQ(read_text(options.trace), "time\n0\n0.1\n0.2\n");
  EXPECT_FALSE(std::filesystem::exists(options.trace + ".partial"));
}

// With --trace-every, the kept trace still ends at the last good step: rows at 0 and 0.3 by the
// interval, then 0.5, the step before the NaN at 0.6, which the interval had skipped.
TEST(Simulator, NanRunWithTraceIntervalKeepsTheLastGoodStep) {
  ScratchDirectory dir;
  NanAfterQuarterSecond network(0.55);
  RunOptions options;
  options.dt = 0.1;
  options.trace = dir.file("every.csv");
  options.trace_every = 3;
  EXPECT_EQ(run_error_of(network, options),
            "state 'integrator.y' is NaN at t = " + output::format_double(6 * 0.1) +
                " s; trace up to t = " + output::format_double(5 * 0.1) + " s kept in '" +
                options.trace + "'");
  EXPECT_EQ(read_text(options.trace), "time\n0\n" + output::format_double(3 * 0.1) + "\n" +
                                          output::format_double(5 * 0.1) + "\n");
}

// A stop request (SIGTERM's handler) ends the run between steps with a RunStopped: the trace
// holds the rows up to the last step before it, all of them whole.
TEST(Simulator, StopRequestKeepsTraceOfGoodSteps) {
  ScratchDirectory dir;
  StopsItselfAt network(0.5);
  RunOptions options;
  options.dt = 0.125;
  options.until = 100.0;
  options.trace = dir.file("stopped.csv");
  std::string message;
  int signal = 0;
  try {
    std::ostringstream out;
    run_command(network, options, out);
  } catch (const RunStopped& e) {
    message = e.what();
    signal = e.signal();
  }
  clear_stop_request();
  EXPECT_EQ(signal, SIGTERM);
  EXPECT_EQ(message, "stopped by SIGTERM at t = 0.5 s; trace up to t = 0.5 s kept in '" +
                         options.trace + "'");
  const std::string text = read_text(options.trace);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const auto commas = std::count(line.begin(), line.end(), ',');
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), commas) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 5);  // t = 0, 0.125, ..., 0.5
  EXPECT_EQ(text.back(), '\n');
}

// A logged signal that becomes infinite stops the run with its name, location and time.
TEST(Simulator, InfiniteSignalStopsRun) {
  ClockWithFlag network(0.5, 0.5);
  RunOptions options;
  options.dt = 0.125;
  EXPECT_EQ(run_error_of(network, options),
            "signal 'inverse' (clock.dnd:4) is infinite at t = 0.5 s");
}

// The summary names the simulated time and steps, and the trace's absolute path and shape.
TEST(Simulator, SummaryReportsTraceOrFinalValues) {
  ScratchDirectory dir;
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  HarmonicOscillator network;
  RunOptions options;
  options.until = 1.0;
  options.trace = "relative.csv";
  std::ostringstream with_trace;
  run_command(network, options, with_trace);
  std::filesystem::current_path(cwd);
  EXPECT_EQ(with_trace.str(), "oscillator: simulated 1 s in 1000 steps of 0.001 s\ntrace: " +
                                  (dir.path() / "relative.csv").string() +
                                  " (1001 rows, 4 columns)\n");

  options.trace.clear();
  options.signals = {"x"};
  std::ostringstream without_trace;
  run_command(network, options, without_trace);
  EXPECT_NE(without_trace.str().find("final values at t = 1 s:\n  x = 0.5403023058"),
            std::string::npos)
      << without_trace.str();
}

// --list-parameters prints name=default (and the override), --list-signals each signal; no run.
TEST(Simulator, ListsParametersAndSignals) {
  HarmonicOscillator network;
  RunOptions options;
  options.list_parameters = true;
  options.list_signals = true;
  options.set = {"x0=2"};
  std::ostringstream out;
  run_command(network, options, out);
  EXPECT_EQ(
      out.str(),
      "x0=1  (set to 2)\nspring.omega=1\n"
      "x  real  oscillator.dnd:3\nv  real  oscillator.dnd:4\nspring.a  real  oscillator.dnd:7\n");
}

// A plant's states follow the network's in x, are named after the plant's joints, and move
// with the plant's dynamics (here a unit spring: q = q0 cos t).
TEST(Simulator, PlantStatesFollowNetworkStates) {
  const PlantDescription description{"arm", "arm.urdf", "", 1, 1};
  PassivePlantNetwork network(description, 0.5, 0.0);
  Simulator simulator(network, std::make_unique<SpringPlant>());
  EXPECT_EQ(
      std::vector<std::string>(simulator.state_names().begin(), simulator.state_names().end()),
      (std::vector<std::string>{"arm.slider.q", "arm.slider.v"}));
  simulator.reset();
  const StepGrid grid = make_step_grid(2.0, 1e-3);
  for (std::int64_t k = 1; k <= grid.steps; ++k) simulator.step_to(grid.time(k));
  EXPECT_NEAR(simulator.state()[0], 0.5 * std::cos(2.0), 1e-12);
  EXPECT_NEAR(simulator.state()[1], -0.5 * std::sin(2.0), 1e-12);
}

// A plant state that turns NaN is named after the plant and its joint.
TEST(Simulator, NanPlantStateIsNamedAfterJoint) {
  const PlantDescription description{"arm", "arm.urdf", "", 1, 1};
  PassivePlantNetwork network(description, 0.5, 0.0);
  Simulator simulator(network,
                      std::make_unique<SpringPlant>(std::numeric_limits<double>::quiet_NaN()));
  simulator.reset();
  try {
    simulator.step_to(1e-3);
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_EQ(std::string(e.what()), "state 'arm.slider.q' is NaN at t = 0.001 s");
  }
}

// A plant model whose size differs from what the network was compiled for is a RunError.
TEST(Simulator, PlantSizeMismatchIsRunError) {
  const PlantDescription description{"arm", "arm.urdf", "", 2, 2};
  PassivePlantNetwork network(description, 0.0, 0.0);
  EXPECT_THROW(Simulator(network, std::make_unique<SpringPlant>()), RunError);
}

// After the first step, stepping and logging allocate nothing, with and without a plant.
TEST(Simulator, StepLoopAllocatesNothing) {
  ScratchDirectory dir;
  HarmonicOscillator oscillator;
  const PlantDescription description{"arm", "arm.urdf", "", 1, 1};
  PassivePlantNetwork with_plant(description, 0.5, 0.0);
  Simulator simulators[] = {Simulator(oscillator, nullptr),
                            Simulator(with_plant, std::make_unique<SpringPlant>(0.1))};
  Network* networks[] = {&oscillator, &with_plant};
  for (int i = 0; i < 2; ++i) {
    const std::vector<SignalInfo> logged = select_signals(*networks[i], {});
    output::TraceWriter trace(dir.file("out" + std::to_string(i) + ".csv"), logged);
    Simulator& simulator = simulators[i];
    simulator.reset();
    trace.write_row(simulator.time());
    const std::size_t before = testing::allocation_count();
    for (int k = 1; k <= 10000; ++k) {
      simulator.step_to(k * 1e-3);
      trace.write_row(simulator.time());
    }
    EXPECT_EQ(testing::allocation_count(), before) << "network " << networks[i]->name();
  }
}

// A whole run (reset, 10000 steps, guards, trace rows) allocates nothing once the simulator and
// the trace exist.
TEST(Simulator, RunAllocatesNothing) {
  ScratchDirectory dir;
  HarmonicOscillator network;
  Simulator simulator(network, nullptr);
  const std::vector<SignalInfo> logged = select_signals(network, {});
  output::TraceWriter trace(dir.file("out.csv"), logged);
  const StepGrid grid = make_step_grid(10.0, 1e-3);
  const std::size_t before = testing::allocation_count();
  const RunResult result = simulator.run(grid, &trace);
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_EQ(result.steps, 10000);
  EXPECT_EQ(trace.rows(), 10001u);
}

// The pendulum URDF (1 kg rod of 1 m, I_hinge = 1/3, COM 0.5 m from the hinge) under no torque
// keeps its energy 0.5 I v^2 - m g l cos q to 1e-6 relative over 10 s at dt = 1e-3.
TEST(Simulator, PendulumConservesEnergy) {
  const std::string urdf = read_text(DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf");
  ASSERT_FALSE(urdf.empty());
  const PlantDescription description{"pendulum", "examples/pendulum/pendulum.urdf", urdf.c_str(), 1,
                                     1};
  PassivePlantNetwork network(description, 1.0, 0.0);
  Simulator simulator(network);
  const double inertia = 1.0 / 3.0, mass = 1.0, g = 9.81, com = 0.5;
  const auto energy = [&] {
    const double q = simulator.state()[0], v = simulator.state()[1];
    return 0.5 * inertia * v * v - mass * g * com * std::cos(q);
  };
  simulator.reset();
  const double initial = energy();
  const StepGrid grid = make_step_grid(10.0, 1e-3);
  double worst = 0.0, lowest_q = 1.0;
  for (std::int64_t k = 1; k <= grid.steps; ++k) {
    simulator.step_to(grid.time(k));
    worst = std::max(worst, std::abs(energy() - initial) / std::abs(initial));
    lowest_q = std::min(lowest_q, simulator.state()[0]);
  }
  EXPECT_LT(worst, 1e-6);
  // It swings through to the mirror angle -1 rad (a pendulum at rest would conserve energy too).
  EXPECT_LT(lowest_q, -0.999);
}

// Stepping a network with a URDF plant (ABA on a preallocated Data) allocates nothing.
TEST(Simulator, PendulumStepLoopAllocatesNothing) {
  const std::string urdf = read_text(DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf");
  const PlantDescription description{"pendulum", "pendulum.urdf", urdf.c_str(), 1, 1};
  PassivePlantNetwork network(description, 1.0, 0.0);
  Simulator simulator(network);
  simulator.reset();
  const std::size_t before = testing::allocation_count();
  for (int k = 1; k <= 1000; ++k) simulator.step_to(k * 1e-3);
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_EQ(
      std::vector<std::string>(simulator.state_names().begin(), simulator.state_names().end()),
      (std::vector<std::string>{"pendulum.hinge.q", "pendulum.hinge.v"}));
}

// A plant whose model size differs from the compiled counts is rejected when loaded.
TEST(Simulator, LoadedPlantSizeMismatchIsRunError) {
  const std::string urdf = read_text(DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf");
  const PlantDescription description{"pendulum", "pendulum.urdf", urdf.c_str(), 2, 2};
  PassivePlantNetwork network(description, 1.0, 0.0);
  EXPECT_THROW(Simulator{network}, RunError);
}

// --control-dt 5e-3 with --dt 1e-3: update() runs at t = 0, 0.005, 0.010, ... only.
TEST(Simulator, ControlPeriodSpacesUpdates) {
  testing::UpdateRecorder network;
  RunOptions options;
  options.until = 0.1;
  options.control_dt = 5e-3;
  options.quiet = true;
  std::ostringstream out;
  run_command(network, options, out);
  ASSERT_EQ(network.calls, 20u);
  for (std::size_t j = 0; j < network.calls; ++j) {
    EXPECT_EQ(network.times[j], static_cast<double>(5 * j) * 1e-3) << j;
  }
  // Default: every step.
  testing::UpdateRecorder every_step;
  options.control_dt = 0.0;
  run_command(every_step, options, out);
  EXPECT_EQ(every_step.calls, 100u);
}

// A control period that is not a whole number of steps is refused.
TEST(Simulator, ControlPeriodMustBeMultipleOfStep) {
  EXPECT_EQ(control_period_steps(0.0, 1e-3), 1);
  EXPECT_EQ(control_period_steps(0.02, 1e-3), 20);
  EXPECT_EQ(control_period_steps(0.3, 0.1), 3);
  EXPECT_THROW(control_period_steps(2.5e-3, 1e-3), RunError);
  EXPECT_THROW(control_period_steps(5e-4, 1e-3), RunError);
}

// A signal that is not logged is guarded too: its going infinite stops the run.
TEST(Simulator, UnloggedSignalIsGuarded) {
  ClockWithFlag network(0.5, 0.5);
  RunOptions options;
  options.dt = 0.125;
  options.signals = {"clock"};
  EXPECT_EQ(run_error_of(network, options),
            "signal 'inverse' (clock.dnd:4) is infinite at t = 0.5 s");
}

}  // namespace
}  // namespace dyson::runtime::simulation
