// `dyson sweep` end to end, as a user runs it: the same results from one worker, two workers,
// two and four MPI ranks; a worker's process or the whole sweep killed with SIGKILL, then
// --resume; a cell that stops on a NaN; and the errors a user meets first.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cli/sweep/results_file.hpp"
#include "tests/support/dyson_run.hpp"

namespace dyson::cli::sweep {
namespace {

namespace fs = std::filesystem;
using test_support::read_text;
using test_support::shell_quote;
using test_support::WorkDirectory;

constexpr const char* kNetwork = "tests/cli/sweep/sweep_learner.dnd";

// The training every cell runs: up to 15 iterations, each failing when the process strays.
std::vector<std::string> training(const std::string& dt = "0.01",
                                  const std::string& iteration_time = "4") {
  return {"--dt",
          dt,
          "--iterations",
          "15",
          "--iteration-time",
          iteration_time,
          "--stop-after-successes",
          "1",
          "--fail-when",
          "fell",
          "--summary-signals",
          "x"};
}

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `prefix dyson sweep ARGS` from the source folder with the tests' simulator cache.
Outcome sweep(WorkDirectory& work, const std::vector<std::string>& args,
              const std::string& prefix = "") {
  static int runs = 0;
  const auto out = work.file("out_" + std::to_string(runs) + ".txt");
  const auto err = work.file("err_" + std::to_string(runs++) + ".txt");
  std::string command = "cd " + shell_quote(DYSON_SOURCE_DIR) +
                        " && DYSON_CACHE_DIR=" + shell_quote(DYSON_TEST_CACHE_DIR) + " " + prefix +
                        " " + shell_quote(DYSON_EXECUTABLE) + " sweep " + kNetwork;
  for (const auto& arg : args) command += " " + shell_quote(arg);
  command += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(command.c_str());
  Outcome outcome;
  if (status != -1 && WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  outcome.out = read_text(out);
  outcome.err = read_text(err);
  return outcome;
}

// mpirun on this host, as root if need be; Open MPI's own allocations at exit are not Dyson's
// leaks (a sanitized build would report them).
std::string mpirun(int ranks) {
  return "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -x "
         "DYSON_CACHE_DIR -x ASAN_OPTIONS -n " +
         std::to_string(ranks);
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// sweep.csv without its wall_s column, which is the only one that may differ between runs.
std::string without_wall_times(const fs::path& csv) {
  const std::string text = read_text(csv);
  std::string kept;
  std::size_t at = 0;
  std::size_t wall_column = 0;
  for (bool header = true; at < text.size(); header = false) {
    const std::size_t end = text.find('\n', at);
    const auto fields = split_csv(std::string_view(text).substr(at, end - at));
    EXPECT_TRUE(fields.has_value());
    if (header) {
      wall_column = static_cast<std::size_t>(std::find(fields->begin(), fields->end(), "wall_s") -
                                             fields->begin());
    }
    for (std::size_t f = 0; f < fields->size(); ++f) {
      if (f != wall_column) kept += csv_field((*fields)[f]) + ",";
    }
    kept += "\n";
    at = end + 1;
  }
  return kept;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream stream(text);
  for (std::string line; std::getline(stream, line);) out.push_back(line);
  return out;
}

std::vector<std::string> sixteen_cells(const fs::path& out) {
  return with({"--grid", "rate=0.5,1", "--grid", "seed=1:8:1", "--out", out.string()}, training());
}

TEST(Sweep, SameResultsFromOneWorkerTwoWorkersAndMpiRanks) {
  WorkDirectory work;
  const Outcome one = sweep(work, with(sixteen_cells(work.file("one")), {"--jobs", "1"}));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string expected = without_wall_times(work.file("one") / "sweep.csv");
  const auto rows = lines(expected);
  ASSERT_EQ(rows.size(), 17u) << expected;
  EXPECT_EQ(rows[0],
            "cell,rate,seed,status,exit_status,iterations,first_success,falls,"
            "simulated_s,x,message,");

  // The table: per rate, over the eight seeds.
  const auto table = lines(one.out);
  ASSERT_GE(table.size(), 3u) << one.out;
  EXPECT_EQ(table[0].substr(0, 19), "rate  cells  learne");

  // A cell's row says what `dyson run` of the same cell says.
  test_support::RunResult direct =
      work.run(kNetwork, with(training(), {"--set", "rate=0.5", "--set", "seed=3", "--summary",
                                           work.file("cell3.csv").string()}));
  ASSERT_EQ(direct.exit_code, 0) << direct.stderr_text;
  const auto summary = lines(read_text(work.file("cell3.csv")));
  const std::size_t iterations = summary.size() - 1;
  const ResultsLayout layout{{"rate", "seed"}, {"x"}};
  const std::string row3 = lines(read_text(work.file("one") / "sweep.csv"))[3];
  const CellResult cell3 = layout.parse_row(row3);
  EXPECT_EQ(cell3.values, (std::vector<std::string>{"0.5", "3"}));
  EXPECT_EQ(cell3.status, "ok");
  EXPECT_EQ(cell3.iterations, static_cast<std::int64_t>(iterations));
  EXPECT_EQ(cell3.falls, static_cast<std::int64_t>(iterations) - 1);
  EXPECT_EQ(cell3.first_success, static_cast<std::int64_t>(iterations));
  EXPECT_EQ(summary.back().substr(summary.back().rfind(',') + 1), cell3.final_values[0]);

  const Outcome two = sweep(work, with(sixteen_cells(work.file("two")), {"--jobs", "2"}));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(without_wall_times(work.file("two") / "sweep.csv"), expected);
  EXPECT_EQ(two.out.substr(0, two.out.find("results:")),
            one.out.substr(0, one.out.find("results:")));

  for (const int ranks : {2, 4}) {
    const auto dir = work.file("ranks" + std::to_string(ranks));
    const Outcome mpi = sweep(work, sixteen_cells(dir), mpirun(ranks));
    ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
    EXPECT_NE(mpi.err.find(std::to_string(ranks) + " ranks"), std::string::npos) << mpi.err;
    EXPECT_EQ(without_wall_times(dir / "sweep.csv"), expected) << ranks << " ranks";
    EXPECT_EQ(mpi.out.substr(0, mpi.out.find("results:")),
              one.out.substr(0, one.out.find("results:")));
  }
  EXPECT_TRUE(fs::is_regular_file(work.file("one") / "table.png"));
  EXPECT_GT(fs::file_size(work.file("one") / "table.png"), 5000u);
}

// The processes whose parent is `pid` (Linux: /proc/PID/task/TID/children).
std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> children;
  std::error_code ec;
  for (const auto& task :
       fs::directory_iterator(fs::path("/proc") / std::to_string(pid) / "task", ec)) {
    std::stringstream stream(read_text(task.path() / "children"));
    for (pid_t child; stream >> child;) children.push_back(child);
  }
  return children;
}

bool running(pid_t pid) {
  const std::string stat = read_text(fs::path("/proc") / std::to_string(pid) / "stat");
  if (stat.empty()) return false;
  const std::size_t close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
}

// Starts `dyson sweep ARGS` in the background; its pid.
pid_t start_sweep(WorkDirectory& work, const std::vector<std::string>& args) {
  std::vector<std::string> words{DYSON_EXECUTABLE, "sweep", kNetwork};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string log = work.file("background.txt").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(DYSON_SOURCE_DIR) != 0) ::_exit(126);
    ::setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Whether `child` is a cell's simulator: the word `--summary` in its argv (NUL-separated), which
// neither the check of the options before the first cell (it has --list-parameters) nor a child
// not yet past exec (the sweep's own argv has only --summary-signals) has alone.
bool is_cell(pid_t child) {
  const std::string argv = read_text(fs::path("/proc") / std::to_string(child) / "cmdline");
  return argv.find("--list-parameters") == std::string::npos &&
         argv.find(std::string("\0--summary\0", 11)) != std::string::npos;
}

// Waits until `pid` has a child that is a cell's simulator and has run for a moment; returns it.
pid_t running_cell(pid_t pid) {
  for (int attempt = 0; attempt < 6000 && running(pid); ++attempt) {
    for (const pid_t child : children_of(pid)) {
      if (!is_cell(child)) continue;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (running(child) && is_cell(child)) return child;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}

int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> slow_cells(const fs::path& out) {
  // A cell that learns, then goes on for 300 s at 0.1 ms in its last iteration: long enough to be
  // killed (about 1.5 s in Release, 3 million steps), short enough for both kill tests to run
  // the whole sweep three times well within a minute, under the sanitizers too.
  return with({"--grid", "seed=1:4:1", "--out", out.string(), "--jobs", "2"},
              training("0.0001", "300"));
}

// The slow sweep run to its end in "reference", and started again in "killed" in the background,
// with a cell running (0 if none came).
struct Interrupted {
  Outcome reference;
  fs::path dir;
  pid_t sweep = 0;
  pid_t cell = 0;
};

Interrupted start_and_wait_for_a_cell(WorkDirectory& work) {
  Interrupted run;
  run.reference = sweep(work, slow_cells(work.file("reference")));
  run.dir = work.file("killed");
  run.sweep = start_sweep(work, slow_cells(run.dir));
  run.cell = running_cell(run.sweep);
  return run;
}

TEST(Sweep, KillOfAWorkerThenResumeRunsOnlyTheMissingCell) {
  WorkDirectory work;
  const Interrupted run = start_and_wait_for_a_cell(work);
  const Outcome& reference = run.reference;
  const fs::path& dir = run.dir;
  const pid_t pid = run.sweep;
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  ASSERT_GT(run.cell, 0) << read_text(work.file("background.txt"));
  ASSERT_EQ(::kill(run.cell, SIGKILL), 0);
  EXPECT_EQ(wait_status(pid), 3) << read_text(work.file("background.txt"));
  const std::string log = read_text(work.file("background.txt"));
  EXPECT_NE(log.find("3 of 4 cells have results; 1 interrupted"), std::string::npos) << log;
  EXPECT_EQ(lines(read_text(dir / "sweep.csv")).size(), 4u);  // the header and three rows

  const Outcome resumed = sweep(work, with(slow_cells(dir), {"--resume"}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("4 cells (3 done), 1 to run"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("[1/1]"), std::string::npos) << resumed.err;
  EXPECT_EQ(resumed.err.find("[2/"), std::string::npos) << resumed.err;
  EXPECT_EQ(without_wall_times(dir / "sweep.csv"),
            without_wall_times(work.file("reference") / "sweep.csv"));
  EXPECT_EQ(resumed.out, reference.out.substr(0, reference.out.find("results:")) +
                             resumed.out.substr(resumed.out.find("results:")));
}

TEST(Sweep, KillOfTheWholeSweepLeavesNoCellRunningAndResumes) {
  WorkDirectory work;
  const Interrupted run = start_and_wait_for_a_cell(work);
  const fs::path& dir = run.dir;
  const pid_t pid = run.sweep;
  ASSERT_EQ(run.reference.exit_code, 0) << run.reference.err;
  ASSERT_GT(run.cell, 0) << read_text(work.file("background.txt"));
  const auto cells = children_of(pid);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  EXPECT_EQ(wait_status(pid), 128 + SIGKILL);
  // The cells' simulators die with the sweep (the parent-death signal): none goes on unseen.
  for (const pid_t child : cells) {
    bool gone = false;
    for (int attempt = 0; attempt < 400 && !gone; ++attempt) {
      gone = !running(child);
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(gone) << "cell process " << child << " outlived the sweep";
  }
  const Outcome resumed = sweep(work, with(slow_cells(dir), {"--resume"}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(without_wall_times(dir / "sweep.csv"),
            without_wall_times(work.file("reference") / "sweep.csv"));
}

TEST(Sweep, ACellThatStopsOnANanIsRecordedAndTheSweepGoesOn) {
  WorkDirectory work;
  const auto dir = work.file("boom");
  const Outcome outcome = sweep(
      work, with({"--grid", "boom=0,10", "--grid", "seed=1,2", "--out", dir.string()}, training()));
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  const ResultsLayout layout{{"boom", "seed"}, {"x"}};
  const auto rows = read_results(dir / "sweep.csv", layout);
  ASSERT_EQ(rows.size(), 4u);
  for (const CellResult& row : rows) {
    if (row.values[0] == "0") {
      EXPECT_EQ(row.status, "ok") << row.message;
      EXPECT_TRUE(row.first_success.has_value());
    } else {
      EXPECT_EQ(row.status, "error");
      EXPECT_EQ(row.exit_status, 1);
      EXPECT_NE(row.message.find("runaway"), std::string::npos) << row.message;
      EXPECT_NE(row.message.find("NaN"), std::string::npos) << row.message;
      EXPECT_FALSE(row.first_success.has_value());
    }
  }
  EXPECT_NE(outcome.out.find("10    2      0        0.00"), std::string::npos) << outcome.out;
}

TEST(Sweep, KeepKeepsEachCellsSummaryAndWeights) {
  WorkDirectory work;
  const auto dir = work.file("kept");
  const Outcome outcome =
      sweep(work, with({"--grid", "seed=1,2", "--out", dir.string(), "--keep"}, training()));
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  for (const char* cell : {"1", "2"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / "cells" / cell / "summary.csv")) << cell;
    EXPECT_GT(fs::file_size(dir / "cells" / cell / "weights.fox"), 1000u) << cell;
  }
}

TEST(Sweep, ErrorsAUserMeetsFirst) {
  WorkDirectory work;
  const auto dir = work.file("errors");
  const auto expect_error = [&](const std::vector<std::string>& args, const std::string& text) {
    const Outcome outcome = sweep(work, args);
    EXPECT_EQ(outcome.exit_code, 1) << outcome.err;
    EXPECT_NE(outcome.err.find(text), std::string::npos) << outcome.err;
  };
  expect_error({"--grid", "seed=1:0:1", "--out", dir.string()},
               "--grid seed: STEP 1 does not lead from 1 to 0");
  expect_error({"--grid", "seed=1,2", "--out", dir.string(), "--jobs", "100000"},
               "--jobs 100000: at most 4096 cells at once per process");
  expect_error({"--grid", "sed=1,2", "--out", dir.string()},
               "a cell's options are refused: error: unknown parameter 'sed'; did you mean "
               "'seed'?");
  expect_error({"--grid", "seed=1,2", "--set", "seed=3", "--out", dir.string()},
               "--grid seed and --set seed=3: one parameter, two values");
  expect_error({"--grid", "seed=1,2", "--out", dir.string(), "--resume"},
               "holds no sweep to resume");
  ASSERT_EQ(sweep(work, {"--grid", "seed=1,2", "--out", dir.string()}).exit_code, 0);
  expect_error({"--grid", "seed=1,2", "--out", dir.string()}, "already holds a sweep");
  expect_error({"--grid", "seed=1,2,3", "--out", dir.string(), "--resume"},
               "holds another sweep: its grids differ");
  // Options that belong to one run, not to a sweep, are not a sweep's.
  const Outcome trace =
      sweep(work, {"--grid", "seed=1", "--out", dir.string(), "--trace", "t.csv"});
  EXPECT_NE(trace.exit_code, 0);
  EXPECT_NE(trace.err.find("--trace"), std::string::npos) << trace.err;
}

}  // namespace
}  // namespace dyson::cli::sweep
