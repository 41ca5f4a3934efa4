#include "runtime/training/training_run.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "runtime/output/number_text.hpp"
#include "runtime/output/trace_writer.hpp"
#include "runtime/recording/recorder.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::training {
namespace {

using Clock = std::chrono::steady_clock;

std::string value_text(const SignalInfo& s) {
  if (s.type == SignalType::boolean) return *static_cast<const bool*>(s.value) ? "1" : "0";
  return output::format_double(*static_cast<const double*>(s.value));
}

// The --fail-when or --succeed-when signal: it must exist and be boolean.
const bool* stop_signal(const Network& network, const std::string& name, const char* option) {
  if (name.empty()) return nullptr;
  const std::vector<std::string> names = {name};
  const std::vector<SignalInfo> found = simulation::select_signals(network, names, option);
  if (found.size() != 1) {
    throw RunError(
        fmt::format("{} {}: '{}' is a vector; a stop condition is one boolean signal, "
                    "e.g. {}",
                    option, name, name, found.front().name));
  }
  const SignalInfo signal = found.front();
  if (signal.type != SignalType::boolean) {
    throw RunError(
        fmt::format("{} {}: the signal ({}) is real; a stop condition is a boolean "
                    "signal",
                    option, name, signal.location));
  }
  return static_cast<const bool*>(signal.value);
}

// The summary CSV, appended one synced row per iteration. On resume, the rows of iterations
// after the checkpoint (done before a crash, but not checkpointed) are dropped first, so that
// summary and checkpoint agree.
class SummaryWriter {
 public:
  SummaryWriter(std::string path, std::string header, bool resume, std::uint64_t keep_rows)
      : path_(std::move(path)) {
    std::string text = header + '\n';
    if (resume) text += kept_rows(header, keep_rows);
    // Atomically in place (as the trace and checkpoints), then opened for appending.
    const std::string partial = path_ + ".partial";
    write_file(partial, text);
    if (std::rename(partial.c_str(), path_.c_str()) != 0) {
      const int error = errno;
      ::unlink(partial.c_str());
      fail("cannot rename", error);
    }
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) fail("cannot open", errno);
  }
  ~SummaryWriter() {
    if (fd_ >= 0) ::close(fd_);
  }
  SummaryWriter(const SummaryWriter&) = delete;
  SummaryWriter& operator=(const SummaryWriter&) = delete;

  void append(const std::string& row) {
    write_all(fd_, row);
    if (::fsync(fd_) != 0 && errno != EINVAL) fail("cannot write", errno);
  }

 private:
  // The existing summary's rows for iterations 1..keep_rows; its header must be `header`.
  std::string kept_rows(const std::string& header, std::uint64_t keep_rows) const {
    std::ifstream in(path_, std::ios::binary);
    if (!in) return {};  // no summary yet: start one
    std::string line;
    std::getline(in, line);
    if (line != header) {
      throw RunError(fmt::format("--summary '{}': its columns '{}' are not this run's '{}'", path_,
                                 line, header));
    }
    std::string rows;
    while (std::getline(in, line)) {
      std::uint64_t iteration = 0;
      std::istringstream(line.substr(0, line.find(','))) >> iteration;
      if (iteration >= 1 && iteration <= keep_rows) rows += line + '\n';
    }
    return rows;
  }

  void write_file(const std::string& path, const std::string& text) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail("cannot create", errno);
    try {
      write_all(fd, text);
    } catch (...) {
      ::close(fd);
      ::unlink(path.c_str());
      throw;
    }
    if (::fsync(fd) != 0 && errno != EINVAL) {
      const int error = errno;
      ::close(fd);
      ::unlink(path.c_str());
      fail("cannot write", error);
    }
    ::close(fd);
  }

  void write_all(int fd, const std::string& text) {
    const char* data = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t written = ::write(fd, data, left);
      if (written < 0) {
        if (errno == EINTR) continue;
        fail("cannot write", errno);
      }
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }

  [[noreturn]] void fail(const char* what, int error) const {
    throw RunError(fmt::format("{} summary '{}': {}", what, path_, std::strerror(error)));
  }

  std::string path_;
  int fd_ = -1;
};

// The one-line display on a terminal: redrawn in place ("\r", erase line) at most four times a
// second, after the first half second (short runs never show it), and at each iteration's end.
class ProgressLine final : public simulation::StepObserver {
 public:
  explicit ProgressLine(std::FILE* out) : out_(out), start_(Clock::now()), last_draw_(start_) {}
  ~ProgressLine() override {
    if (drawn_) std::fputc('\n', out_);
  }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  void begin_iteration(std::int64_t iteration, double simulated_before) {
    iteration_ = iteration;
    simulated_before_ = simulated_before;
  }
  void set_best(double best) { best_ = best; }

  // Reads the clock only every 256 steps: the step loop stays as fast as without it.
  void after_step(double t) override {
    if (++steps_ % 256 != 0) return;
    const Clock::time_point now = Clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(250) ||
        now - start_ < std::chrono::milliseconds(500)) {
      return;
    }
    draw(t, now);
  }
  void end_iteration(double duration) {
    const Clock::time_point now = Clock::now();
    if (now - start_ >= std::chrono::milliseconds(500)) draw(duration, now);
  }

 private:
  void draw(double t, Clock::time_point now) {
    last_draw_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    // A fixed buffer: drawing allocates nothing.
    char line[160];
    const double best = std::max(best_, t);
    const double rate = wall > 0.0 ? (simulated_before_ + t) / wall : 0.0;
    const auto written = fmt::format_to_n(line, sizeof line - 1,
                                          "\r\033[Kiteration {}: {:.1f} s, best {:.1f} s, {:.3g} "
                                          "simulated s per s",
                                          iteration_, t, best, rate);
    line[std::min(written.size, sizeof line - 1)] = '\0';
    std::fputs(line, out_);
    std::fflush(out_);
    drawn_ = true;
  }

  std::FILE* out_;
  Clock::time_point start_, last_draw_;
  std::int64_t iteration_ = 0;
  std::int64_t steps_ = 0;
  double simulated_before_ = 0.0;
  double best_ = 0.0;
  bool drawn_ = false;
};

// The iterations from `iteration` on (left at the one that threw, if one does).
void run_iterations(Network& network, simulation::Simulator& simulator,
                    const simulation::RunOptions& options, output::TraceWriter* trace,
                    recording::Recorder* recording, const simulation::StopSignals& stop,
                    const std::vector<SignalInfo>& summary_signals,
                    const simulation::StepGrid& grid, SummaryWriter* summary, ProgressLine* line,
                    std::int64_t& iteration, TrainingResult& result) {
  TrainingProgress& state = result.progress;
  for (; iteration <= options.iterations; ++iteration) {
    if (options.stop_after_successes > 0 &&
        state.unfailed_streak >= static_cast<std::uint64_t>(options.stop_after_successes)) {
      break;
    }
    if (trace != nullptr) trace->set_iteration(iteration);
    if (recording != nullptr) recording->begin_iteration(iteration);
    if (line) {
      line->begin_iteration(iteration, result.simulated_seconds);
      line->set_best(state.best_duration);
    }
    result.last = simulator.run(grid, trace, stop, line, recording);
    const double duration = result.last.final_time;
    if (recording != nullptr) {
      recording->end_iteration(duration, simulator.state(),
                               result.last.failed      ? recording::IterationEnd::failed
                               : result.last.succeeded ? recording::IterationEnd::succeeded
                                                       : recording::IterationEnd::time_limit);
    }

    ++result.iterations_run;
    result.simulated_seconds += duration;
    if (result.last.failed) ++result.failures;
    state.iterations_completed = static_cast<std::uint64_t>(iteration);
    state.unfailed_streak = result.last.failed ? 0 : state.unfailed_streak + 1;
    state.best_duration = std::max(state.best_duration, duration);

    if (summary) {
      std::string row = fmt::format("{},{},{}", iteration, output::format_double(duration),
                                    result.last.failed      ? "failed"
                                    : result.last.succeeded ? "succeeded"
                                                            : "time_limit");
      for (const SignalInfo& s : summary_signals) row += "," + value_text(s);
      summary->append(row + '\n');
      result.summarized_iteration = state.iterations_completed;
    }
    // After the summary row: a crash in between repeats this iteration on resume, and the
    // summary drops its row then.
    if (!options.save.empty()) {
      save_checkpoint(options.save, network, state);
      result.saved_iteration = state.iterations_completed;
      result.saved = true;
    }
    if (line) line->end_iteration(duration);
  }
}

}  // namespace

std::string progress_text(std::int64_t iteration, double duration, double best,
                          double simulated_per_wall_second) {
  return fmt::format("iteration {}: {:.1f} s, best {:.1f} s, {:.3g} simulated s per s", iteration,
                     duration, best, simulated_per_wall_second);
}

TrainingResult run_training(Network& network, simulation::Simulator& simulator,
                            const simulation::RunOptions& options, output::TraceWriter* trace,
                            std::FILE* progress, recording::Recorder* recording) {
  const simulation::StopSignals stop{stop_signal(network, options.fail_when, "--fail-when"),
                                     stop_signal(network, options.succeed_when, "--succeed-when")};
  // Only the signals asked for (select_signals would give all of them for none).
  const std::vector<SignalInfo> summary_signals =
      options.summary_signals.empty()
          ? std::vector<SignalInfo>{}
          : simulation::select_signals(network, options.summary_signals, "--summary-signals");
  const simulation::StepGrid grid = simulation::make_step_grid(
      options.iteration_time > 0.0 ? options.iteration_time : options.until, options.dt);

  TrainingResult result;
  TrainingProgress& state = result.progress;
  simulator.prepare(grid.dt);  // the learning blocks exist from here on
  const auto load = [&](const std::string& path, const char* option) {
    std::string warning;
    try {
      const bool weights_only = std::string_view(option) == "--load";
      const TrainingProgress loaded = load_checkpoint(path, network, &warning, weights_only);
      if (!warning.empty() && !options.quiet) {
        std::fputs(fmt::format("warning: {}: {}\n", option, warning).c_str(), stderr);
      }
      return loaded;
    } catch (const RunError& e) {
      throw RunError(fmt::format("{}: {}", option, e.what()));
    }
  };
  if (!options.load.empty()) static_cast<void>(load(options.load, "--load"));
  if (!options.resume.empty()) {
    state = load(options.resume, "--resume");
    result.summarized_iteration = state.iterations_completed;
    if (options.save == options.resume) {
      result.saved_iteration = state.iterations_completed;
      result.saved = true;
    }
  }
  for (Learner* learner : network.learners()) learner->set_learning(!options.no_learning);

  std::unique_ptr<SummaryWriter> summary;
  if (!options.summary.empty()) {
    std::string header = "iteration,duration,end";
    for (const SignalInfo& s : summary_signals) header += std::string(",") + s.name;
    summary = std::make_unique<SummaryWriter>(options.summary, header, !options.resume.empty(),
                                              state.iterations_completed);
  }
  std::unique_ptr<ProgressLine> line;
  if (progress != nullptr) line = std::make_unique<ProgressLine>(progress);

  std::int64_t iteration = static_cast<std::int64_t>(state.iterations_completed) + 1;
  try {
    run_iterations(network, simulator, options, trace, recording, stop, summary_signals, grid,
                   summary.get(), line.get(), iteration, result);
  } catch (const RunError&) {
    // What the failed run leaves: the summary's rows and the checkpoint of the iterations
    // before this one (they were appended and saved as each ended).
    std::string note;
    if (options.iterations > 1 || !options.resume.empty()) {
      note = fmt::format(" (iteration {})", iteration);
    }
    // As the files stand: a write that failed (a full disk) left the one before.
    const std::uint64_t summarized = result.summarized_iteration;
    if (!options.summary.empty()) {
      note += summarized > 0 ? fmt::format("; summary '{}' holds iterations 1 to {}",
                                           options.summary, summarized)
                             : fmt::format("; summary '{}' holds no iteration", options.summary);
    }
    if (!options.save.empty()) {
      note += result.saved
                  ? fmt::format("; checkpoint '{}' is of iteration {}", options.save,
                                result.saved_iteration)
                  : fmt::format("; checkpoint '{}' not written (no iteration saved)", options.save);
    }
    rethrow_with_note(note);
  }
  // A run that had nothing left to do (a resumed, finished run) still leaves its checkpoint.
  if (!options.save.empty() && result.iterations_run == 0) {
    save_checkpoint(options.save, network, state);
  }
  return result;
}

}  // namespace dyson::runtime::training
