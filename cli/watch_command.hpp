// `dyson run FILE --watch`: runs the system, then runs it again whenever its DND file, one of
// its imports, or its plant's model or terrain is saved (a run still going is stopped first),
// until Ctrl-C. For teaching: edit a gain, save, see the new run.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace dyson::cli {

// Starts a run in a child process and returns its pid, or -1 (reported on `err`) if it cannot.
// The child ends its run on SIGTERM with its files whole (runtime/simulation/stop_request.hpp).
using RunStarter = std::function<pid_t(std::ostream& err)>;

// One compilation of the watched sources.
struct WatchedBuild {
  RunStarter start;                            // empty: it did not compile (reported)
  std::vector<std::filesystem::path> sources;  // the files it read
};

// Runs the simulator executable with `arguments` (`--aot`).
RunStarter simulator_process(std::filesystem::path simulator, std::vector<std::string> arguments);
// Runs `run` in a forked child, which exits with the status it returns (the JIT: the child
// compiles and runs the network, so that this process stays single-threaded).
RunStarter forked_run(std::function<int()> run);

// Calls `build` (which prints its own diagnostics), starts the run, and repeats whenever a
// source changes. Polls the sources' modification times and sizes every 100 ms (editors that
// save by renaming are seen as well). Returns 130 after SIGINT, 143 after SIGTERM; messages go
// to `err`.
int run_watching(const std::function<WatchedBuild()>& build, std::ostream& err);

}  // namespace dyson::cli
