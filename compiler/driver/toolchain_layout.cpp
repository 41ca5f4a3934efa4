#include "compiler/driver/toolchain_layout.hpp"

namespace dyson::compiler {

namespace fs = std::filesystem;

// The DYSON_LAYOUT_* macros are string literals set by compiler/CMakeLists.txt: absolute build
// paths, or, with DYSON_LAYOUT_INSTALLED, paths relative to the install prefix.
#if !defined(DYSON_LAYOUT_INCLUDE) || !defined(DYSON_LAYOUT_SIMULATOR_MAIN) || \
    !defined(DYSON_LAYOUT_RUNTIME) || !defined(DYSON_LAYOUT_DYNAMICS) ||       \
    !defined(DYSON_LAYOUT_BLOCK_LIBRARY) || !defined(DYSON_LAYOUT_VIEWER)
#error "toolchain_layout.cpp is compiled only with the layout CMake gives it"
#endif

namespace {

fs::path base_directory() {
#ifdef DYSON_LAYOUT_INSTALLED
  // <prefix>/<bindir>/dyson: the prefix is DYSON_LAYOUT_PREFIX_FROM_BINDIR above the
  // executable's folder. A symlink to it (/usr/local/bin/dyson -> ...) resolves to the real file.
  std::error_code error;
  const fs::path executable = fs::canonical("/proc/self/exe", error);
  return (executable.parent_path() / DYSON_LAYOUT_PREFIX_FROM_BINDIR).lexically_normal();
#else
  return {};
#endif
}

ToolchainLayout make_layout() {
  const fs::path base = base_directory();
  return {base / DYSON_LAYOUT_INCLUDE,       base / DYSON_LAYOUT_SIMULATOR_MAIN,
          base / DYSON_LAYOUT_RUNTIME,       base / DYSON_LAYOUT_DYNAMICS,
          base / DYSON_LAYOUT_BLOCK_LIBRARY, base / DYSON_LAYOUT_VIEWER};
}

}  // namespace

const ToolchainLayout& toolchain_layout() {
  static const ToolchainLayout layout = make_layout();
  return layout;
}

}  // namespace dyson::compiler
