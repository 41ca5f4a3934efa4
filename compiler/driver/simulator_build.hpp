// Turns generated C++ into a simulator executable with the system C++ compiler, linked against
// the runtime and dynamics libraries; a large network's sections (codegen/cpp_sections.hpp) are
// compiled in parallel, one per core, then linked. Builds are cached by content: the same
// generated code against the same libraries is compiled once.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace dyson::compiler {

class BuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// $DYSON_CACHE_DIR, else $XDG_CACHE_HOME/dyson, else ~/.cache/dyson.
std::filesystem::path cache_directory();

struct SimulatorBuild {
  std::filesystem::path executable;  // inside the cache
  bool reused = false;               // true when nothing had changed
};

// Compiles `cpp` (a generated network named `system_name`) unless the cache has it.
// Throws BuildError when the C++ compiler cannot be run or fails.
SimulatorBuild build_simulator(const std::string& cpp, const std::string& system_name);

}  // namespace dyson::compiler
