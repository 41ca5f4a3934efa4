#include "compiler/driver/process.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

extern char** environ;

namespace dyson::compiler {

namespace {

pid_t start(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (rc != 0) throw ProcessError("cannot run '" + argv[0] + "': " + std::strerror(rc));
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw ProcessError(std::string("waitpid: ") + std::strerror(errno));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int run_process(const std::vector<std::string>& argv) {
  return wait_for(start(argv));
}

std::vector<int> run_processes(const std::vector<std::vector<std::string>>& commands,
                               std::size_t parallel) {
  parallel = std::max<std::size_t>(parallel, 1);
  std::vector<int> statuses(commands.size(), 0);
  std::vector<pid_t> running(commands.size(), 0);
  // Oldest first: the commands are of about the same length.
  std::size_t next = 0, done = 0;
  try {
    while (done < commands.size()) {
      while (next < commands.size() && next - done < parallel) {
        running[next] = start(commands[next]);
        ++next;
      }
      statuses[done] = wait_for(running[done]);
      ++done;
    }
  } catch (const ProcessError&) {
    for (; done < next; ++done) wait_for(running[done]);
    throw;
  }
  return statuses;
}

}  // namespace dyson::compiler
