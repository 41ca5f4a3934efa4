// Test support for install_tests: shell commands with their output, and one installed Dyson per
// test process, in a prefix that has been moved after `cmake --install` (so that only relative
// paths can work).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace dyson::test_install {

namespace fs = std::filesystem;

inline std::string quote(const fs::path& path) {
  std::string out = "'";
  for (char c : path.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Output {
  int exit_code = -1;  // -1: did not exit normally
  std::string text;    // stdout and stderr
};

// Runs `command` with sh, its output (both streams) kept in `log`.
inline Output shell(const std::string& command, const fs::path& log) {
  const std::string full = "(" + command + ") >" + quote(log) + " 2>&1";
  const int status = std::system(full.c_str());
  Output out;
  if (status != -1 && WIFEXITED(status)) out.exit_code = WEXITSTATUS(status);
  out.text = read_text(log);
  return out;
}

// The test process's folder, then a Dyson installed there and moved.
inline const fs::path& work_directory() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(DYSON_TEST_WORK_DIR) / std::to_string(::getpid());
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

inline const fs::path& moved_prefix() {
  static const fs::path prefix = [] {
    const fs::path installed = work_directory() / "installed";
    const fs::path moved = work_directory() / "moved" / "dyson";
    const auto out = shell(std::string(quote(DYSON_CMAKE)) + " --install " +
                               quote(DYSON_BINARY_DIR) + " --prefix " + quote(installed),
                           work_directory() / "install.log");
    if (out.exit_code != 0) throw std::runtime_error("cmake --install failed:\n" + out.text);
    fs::create_directories(moved.parent_path());
    fs::rename(installed, moved);
    return moved;
  }();
  return prefix;
}

// Environment for commands that must see only the installed Dyson: no DYSON_PATH, a private
// simulator cache.
inline std::string clean_environment() {
  return "unset DYSON_PATH DYSON_VIEWER_DIR DYSON_CXX; export DYSON_CACHE_DIR=" +
         quote(work_directory() / "cache") + "; ";
}

}  // namespace dyson::test_install
