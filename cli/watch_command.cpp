#include "cli/watch_command.hpp"

#include "runtime/simulation/stop_request.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <ostream>
#include <set>
#include <thread>

extern char** environ;

namespace dyson::cli {

namespace {

namespace fs = std::filesystem;
namespace simulation = runtime::simulation;

// What a save changes: the modification time and the size (-1: the file is missing, as between
// an editor's delete and rename).
struct Stamp {
  fs::file_time_type time{};
  std::intmax_t size = -1;
  bool operator==(const Stamp&) const = default;
};

Stamp stamp_of(const fs::path& p) {
  std::error_code ec;
  Stamp s;
  s.time = fs::last_write_time(p, ec);
  if (ec) return {};
  const auto size = fs::file_size(p, ec);
  s.size = ec ? -1 : static_cast<std::intmax_t>(size);
  return s;
}

// Stops a run still going and waits for it (its handler leaves its files whole).
void stop(pid_t& pid) {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  pid = -1;
}

}  // namespace

RunStarter simulator_process(fs::path simulator, std::vector<std::string> arguments) {
  return [simulator = std::move(simulator), arguments = std::move(arguments)](std::ostream& err) {
    std::vector<std::string> words{simulator.string()};
    words.insert(words.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int error = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
    if (error != 0) {
      err << "dyson: error: cannot run '" << words[0] << "': " << std::strerror(error) << "\n";
      return static_cast<pid_t>(-1);
    }
    return pid;
  };
}

RunStarter forked_run(std::function<int()> run) {
  return [run = std::move(run)](std::ostream& err) {
    // What is buffered here must not be written twice.
    err.flush();
    std::cout.flush();
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) {
      err << "dyson: error: cannot start a run: " << std::strerror(errno) << "\n";
      return static_cast<pid_t>(-1);
    }
    if (pid > 0) return pid;
    const int status = run();
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    // Not exit(): the child shares this process's static objects, which are the parent's to
    // destroy.
    _exit(status);
  };
}

int run_watching(const std::function<WatchedBuild()>& build, std::ostream& err) {
  simulation::install_stop_handlers();
  // Every file any compilation read: an import stays watched while a mistake in the file that
  // imports it keeps it from being read.
  std::set<fs::path> watched;
  for (;;) {
    const auto started = fs::file_time_type::clock::now();
    const WatchedBuild built = build();
    watched.insert(built.sources.begin(), built.sources.end());
    std::map<fs::path, Stamp> stamps;
    bool changed_meanwhile = false;  // saved while it compiled
    for (const auto& p : watched) {
      stamps[p] = stamp_of(p);
      changed_meanwhile |= stamps[p].size >= 0 && stamps[p].time >= started;
    }
    pid_t pid = built.start && !changed_meanwhile ? built.start(err) : -1;
    if (!changed_meanwhile) {
      err << "dyson: watching " << stamps.size() << " file" << (stamps.size() == 1 ? "" : "s")
          << "; save one to run again, Ctrl-C to stop" << std::endl;
    }
    std::string changed;
    while (changed.empty() && !changed_meanwhile) {
      if (const int signal = simulation::stop_requested()) {
        stop(pid);
        return 128 + signal;
      }
      if (pid > 0) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) {
          pid = -1;
          if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
            err << "dyson: the run ended with exit status " << WEXITSTATUS(status) << std::endl;
          }
        }
      }
      for (const auto& [path, stamp] : stamps) {
        const Stamp now = stamp_of(path);
        if (now.size >= 0 && !(now == stamp)) changed = path.string();
      }
      if (changed.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    stop(pid);
    err << "dyson: " << (changed.empty() ? std::string("a source") : changed)
        << " changed; running again" << std::endl;
  }
}

}  // namespace dyson::cli
