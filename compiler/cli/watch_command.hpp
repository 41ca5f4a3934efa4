// `dyson run FILE --watch`: runs the system, then runs it again whenever its DND file, one of
// its imports, or its plant's model or terrain is saved (a run still going is stopped first),
// until Ctrl-C. For teaching: edit a gain, save, see the new run.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace dyson::cli {

// One compilation of the watched sources.
struct WatchedBuild {
  std::optional<std::filesystem::path> simulator;  // nullopt: it did not compile (reported)
  std::vector<std::filesystem::path> sources;      // the files it read
};

// Calls `build` (which prints its own diagnostics), runs the simulator with `arguments`, and
// repeats whenever a source changes. Polls the sources' modification times and sizes every
// 100 ms (editors that save by renaming are seen as well). Returns 130 after SIGINT, 143 after
// SIGTERM; messages go to `err`.
int run_watching(const std::function<WatchedBuild()>& build,
                 const std::vector<std::string>& arguments, std::ostream& err);

}  // namespace dyson::cli
