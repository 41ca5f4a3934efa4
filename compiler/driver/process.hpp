// Runs other programs (the C++ compiler, Graphviz's dot) and waits for them.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace dyson::compiler {

class ProcessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs argv[0] (searched on PATH) with `argv`; returns its exit status (128 + signal if it was
// killed). Throws ProcessError when it cannot be started.
int run_process(const std::vector<std::string>& argv);

// Runs every command, at most `parallel` at a time, and returns their exit statuses in order.
// Throws ProcessError when one cannot be started (after waiting for those already running).
std::vector<int> run_processes(const std::vector<std::vector<std::string>>& commands,
                               std::size_t parallel);

}  // namespace dyson::compiler
