// Runs another program (the C++ compiler, Graphviz's dot) and waits for it.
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

}  // namespace dyson::compiler
