// Turns generated C++ into a simulator executable with the system C++ compiler, linked against
// the runtime and dynamics libraries; a large network's sections (codegen/cpp_sections.hpp) are
// compiled in parallel, one per core, then linked. Builds are cached by content: the same
// generated code against the same libraries is compiled once.
#pragma once

#include "compiler/driver/cache_directory.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

namespace dyson::compiler {

class BuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimulatorBuild {
  std::filesystem::path executable;  // inside the cache
  bool reused = false;               // true when nothing had changed
  // Keeps the cache (cache_directory.hpp) from evicting the simulator while this lives: keep it
  // until the simulator has been run (exec'd, or spawned for the last time) or copied.
  EntryLease lease;
};

// Compiles `cpp` (a generated network named `system_name`) unless the cache has it; a new
// build may evict the least recently used entries to keep the cache to its bound.
// Throws BuildError when the C++ compiler cannot be run or fails.
SimulatorBuild build_simulator(const std::string& cpp, const std::string& system_name);

}  // namespace dyson::compiler
