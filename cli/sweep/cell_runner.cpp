#include "cli/sweep/cell_runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>

#include "runtime/output/number_text.hpp"

namespace dyson::cli::sweep {
namespace {

namespace fs = std::filesystem;

// A child that could not exec its simulator exits with this status (as a shell does).
constexpr int kCannotRun = 127;
// At most this much of a failed cell's error output goes into its row.
constexpr std::size_t kMessageLimit = 2000;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The child's error output as one line: its lines joined by "; ", the end kept if it is long.
std::string message_of(const fs::path& errors) {
  std::string text = read_text(errors);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::string joined;
  for (const char c : text) {
    if (c == '\n') {
      joined += "; ";
    } else if (c != '\r') {
      joined += c;
    }
  }
  if (joined.size() > kMessageLimit) joined = "..." + joined.substr(joined.size() - kMessageLimit);
  return joined;
}

// Forks and execs `argv` with stdout and stderr to the two files; returns the wait status.
int run_child(const std::vector<std::string>& argv, const fs::path& output,
              const fs::path& errors) {
  // Everything the child needs is made before fork(): after it only async-signal-safe calls.
  std::vector<char*> args;
  for (const std::string& word : argv) args.push_back(const_cast<char*>(word.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return -errno;
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(kCannotRun);  // the sweep died before prctl
    // O_CLOEXEC: the simulator gets the copies on 1 and 2, not these descriptors as well.
    const int out = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err = ::open(errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out < 0 || err < 0 || ::dup2(out, STDOUT_FILENO) < 0 || ::dup2(err, STDERR_FILENO) < 0) {
      ::_exit(kCannotRun);
    }
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    ::execv(args[0], args.data());
    const char* reason = std::strerror(errno);
    const char prefix[] = "error: cannot run the simulator: ";
    [[maybe_unused]] auto a = ::write(STDERR_FILENO, prefix, sizeof prefix - 1);
    [[maybe_unused]] auto b = ::write(STDERR_FILENO, reason, std::strlen(reason));
    ::_exit(kCannotRun);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -errno;
  }
  return status;
}

// Killed by one of these, or exiting 128 + SIGINT or SIGTERM (the simulator's own handlers), a
// run was stopped from outside.
bool interrupted_from_outside(int signal) {
  return signal == SIGKILL || signal == SIGTERM || signal == SIGINT || signal == SIGHUP;
}

}  // namespace

void read_iteration_summary(const fs::path& summary, const CellCommand& command,
                            CellResult& result) {
  std::ifstream in(summary, std::ios::binary);
  if (!in) return;  // the run stopped before its first iteration ended
  std::string line;
  std::getline(in, line);
  const std::size_t columns = 3 + command.summary_signals.size();
  result.final_values.assign(command.summary_signals.size(), "");
  while (std::getline(in, line)) {
    const auto fields = split_csv(line);
    if (!fields || fields->size() != columns) {
      throw ResultsError(fmt::format("{}: a row of {} fields, expected {}", summary.string(),
                                     fields ? fields->size() : 0, columns));
    }
    const auto& f = *fields;
    const auto duration = runtime::output::parse_finite_double(f[1]);
    if (!duration) throw ResultsError(fmt::format("{}: duration '{}'", summary.string(), f[1]));
    ++result.iterations;
    result.simulated_seconds += *duration;
    const bool failed = f[2] == "failed";
    result.falls += failed ? 1 : 0;
    const bool learned = command.success_needs_succeeded ? f[2] == "succeeded" : !failed;
    if (learned && !result.first_success) {
      std::int64_t iteration = 0;
      const auto [end, error] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), iteration);
      if (error != std::errc() || end != f[0].data() + f[0].size()) {
        throw ResultsError(fmt::format("{}: iteration '{}'", summary.string(), f[0]));
      }
      result.first_success = iteration;
    }
    result.final_values.assign(f.begin() + 3, f.end());
  }
}

std::optional<CellResult> run_cell(const CellCommand& command, std::size_t cell,
                                   const std::vector<std::string>& values) {
  const fs::path directory = command.cells_directory / std::to_string(cell);
  std::error_code ignored;
  fs::remove_all(directory, ignored);  // what an interrupted earlier run of this cell left
  fs::create_directories(directory);
  const fs::path summary = directory / "summary.csv";

  std::vector<std::string> argv = command.program;
  argv.insert(argv.end(), command.run_arguments.begin(), command.run_arguments.end());
  for (std::size_t g = 0; g < command.grids.size(); ++g) {
    argv.push_back("--set");
    argv.push_back(command.grids[g] + "=" + values[g]);
  }
  argv.push_back("--summary");
  argv.push_back(summary.string());
  if (command.keep) {
    argv.push_back("--save");
    argv.push_back((directory / "weights.fox").string());
  }

  CellResult result;
  result.cell = cell;
  result.values = values;
  const auto start = std::chrono::steady_clock::now();
  const int status = run_child(argv, directory / "output.txt", directory / "errors.txt");
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // A run stopped from outside is no result: the cell stays to be run.
  const bool interrupted =
      (status >= 0 && WIFSIGNALED(status) && interrupted_from_outside(WTERMSIG(status))) ||
      (status >= 0 && WIFEXITED(status) &&
       (WEXITSTATUS(status) == 128 + SIGINT || WEXITSTATUS(status) == 128 + SIGTERM));
  if (interrupted) {
    fs::remove_all(directory, ignored);
    return std::nullopt;
  }
  if (status < 0) {
    result.status = "crashed";
    result.exit_status = kCannotRun;
    result.message = fmt::format("cannot start the simulator: {}", std::strerror(-status));
  } else if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    result.status = "crashed";
    result.exit_status = 128 + signal;
    result.message = fmt::format("killed by signal {} ({})", signal, ::strsignal(signal));
    const std::string errors = message_of(directory / "errors.txt");
    if (!errors.empty()) result.message += "; " + errors;
  } else {
    result.exit_status = WEXITSTATUS(status);
    result.status = result.exit_status == 0 ? "ok" : result.exit_status == 1 ? "error" : "crashed";
    if (result.exit_status != 0) result.message = message_of(directory / "errors.txt");
  }
  try {
    read_iteration_summary(summary, command, result);
  } catch (const ResultsError& e) {
    result.status = "crashed";
    result.message = e.what();
  }
  if (!command.keep) fs::remove_all(directory, ignored);
  return result;
}

}  // namespace dyson::cli::sweep
