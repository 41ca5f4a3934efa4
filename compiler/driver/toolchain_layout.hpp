// Where a `dyson` finds what it does not hold itself: the headers and libraries `dyson build`
// compiles and links simulators with, the block library `import` searches, the viewer's bundle.
//
// One .cpp, compiled twice (compiler/CMakeLists.txt): the build tree's `dyson` (and the tests)
// get this build's absolute paths; the installed `dyson` gets paths relative to the install
// prefix, found from its own executable (/proc/self/exe), so the prefix can be moved and the
// installed files hold no path of the build machine.
#pragma once

#include <filesystem>

namespace dyson::compiler {

struct ToolchainLayout {
  std::filesystem::path include_directory;  // -I for generated code: runtime/network.hpp below it
  std::filesystem::path simulator_main_library;  // libdyson_simulator_main.a: a simulator's main()
  std::filesystem::path runtime_library;         // libdyson_runtime.so
  std::filesystem::path dynamics_library;        // libdyson_dynamics.so
  std::filesystem::path block_library;           // lib/*.dnd
  std::filesystem::path viewer_directory;        // index.html, viewer.js, viewer.css
};

// This executable's layout, computed once.
const ToolchainLayout& toolchain_layout();

}  // namespace dyson::compiler
