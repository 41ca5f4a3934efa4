#include "compiler/driver/simulator_build.hpp"

#include "compiler/codegen/cpp_sections.hpp"
#include "compiler/driver/cache_directory.hpp"
#include "compiler/driver/content_hash.hpp"
#include "compiler/driver/process.hpp"
#include "compiler/driver/toolchain_layout.hpp"
#include "compiler/toolchain_paths.hpp"
#include "compiler/version.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <thread>
#include <vector>

namespace dyson::compiler {

namespace fs = std::filesystem;

namespace {

// A library's identity for the cache: rebuilding it changes its size or time.
std::string file_stamp(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  const auto time = fs::last_write_time(p, ec);
  return p.string() + ":" + std::to_string(size) + ":" +
         std::to_string(time.time_since_epoch().count());
}

// The compiler and the flags it compiles generated code with.
std::vector<std::string> compiler_and_flags() {
  const char* cxx = std::getenv("DYSON_CXX");
  const bool other_compiler = cxx && *cxx;
  std::vector<std::string> cmd{other_compiler ? cxx : kCxxCompiler, "-std=c++20"};
  // The tuned flags are for the configured compiler; another one gets plain -O2.
  if (other_compiler) {
    cmd.emplace_back("-O2");
  } else {
    cmd.insert(cmd.end(), std::begin(kGeneratedCodeFlags), std::end(kGeneratedCodeFlags));
  }
  cmd.insert(cmd.end(), kSanitizerFlags.begin(), kSanitizerFlags.end());
  cmd.insert(cmd.end(), {"-w",  // generated code is Dyson's responsibility, not the user's
                         "-I" + toolchain_layout().include_directory.string()});
  return cmd;
}

std::vector<std::string> libraries() {
  const ToolchainLayout& layout = toolchain_layout();
  return {layout.simulator_main_library.string(), layout.runtime_library.string(),
          layout.dynamics_library.string(), "-lfmt",
          "-Wl,-rpath," + layout.runtime_library.parent_path().string() + ":" +
              layout.dynamics_library.parent_path().string()};
}

// The commands that build the simulator `output` from the generated C++ in `source`, in order:
// with one section, one compile-and-link; with several, a compile per section (to objects
// "section<k><object_suffix>" beside `output`, to be run in parallel), then the link.
std::vector<std::vector<std::string>> build_commands(const fs::path& source, std::size_t sections,
                                                     const fs::path& output,
                                                     const std::string& object_suffix) {
  std::vector<std::vector<std::string>> commands;
  if (sections <= 1) {
    auto cmd = compiler_and_flags();
    cmd.insert(cmd.end(), {source.string(), "-o", output.string()});
    const auto libs = libraries();
    cmd.insert(cmd.end(), libs.begin(), libs.end());
    commands.push_back(std::move(cmd));
    return commands;
  }
  const char* cxx = std::getenv("DYSON_CXX");
  std::vector<std::string> link{cxx && *cxx ? cxx : kCxxCompiler};
  link.insert(link.end(), kSanitizerFlags.begin(), kSanitizerFlags.end());
  for (std::size_t k = 0; k < sections; ++k) {
    const fs::path object = output.parent_path() / ("section" + std::to_string(k) + object_suffix);
    auto cmd = compiler_and_flags();
    cmd.insert(cmd.end(), {"-DDYSON_SECTION=" + std::to_string(k), "-c", source.string(), "-o",
                           object.string()});
    commands.push_back(std::move(cmd));
    link.push_back(object.string());
  }
  link.insert(link.end(), {"-o", output.string()});
  const auto libs = libraries();
  link.insert(link.end(), libs.begin(), libs.end());
  commands.push_back(std::move(link));
  return commands;
}

// The simulator of `entry`, held, if the cache has it.
std::optional<SimulatorBuild> cached_simulator(const fs::path& entry,
                                               const std::string& system_name) {
  auto lease = EntryLease::take(entry);
  std::error_code ec;
  if (!lease || !fs::is_regular_file(entry / system_name, ec)) return std::nullopt;
  mark_used(entry);
  return SimulatorBuild{entry / system_name, true, std::move(*lease)};
}

}  // namespace

SimulatorBuild build_simulator(const std::string& cpp, const std::string& system_name) {
  // Absolute, so that no path handed to the compiler starts with '-' or '@' (an option or a
  // response file to g++) whatever DYSON_CACHE_DIR holds; the commands are argv vectors
  // (process.cpp: posix_spawnp, no shell), so spaces, quotes, `$()` and backticks are only text.
  std::error_code absolute_ec;
  fs::path dir = fs::absolute(cache_directory(), absolute_ec);
  if (absolute_ec) dir = cache_directory();
  // The key covers everything the executable depends on: the code, the commands (so the
  // compiler, its flags and kSanitizerFlags), the libraries.
  std::string key_text = cpp;
  // (append, not operator+: g++ 12 reports a false -Wrestrict on the latter at -O3)
  const std::size_t sections = codegen::section_count(cpp);
  for (const auto& command : build_commands("network.cpp", sections, "simulator", ".o")) {
    for (const auto& word : command) key_text.append("\n").append(word);
  }
  const ToolchainLayout& layout = toolchain_layout();
  for (const fs::path& lib :
       {layout.simulator_main_library, layout.runtime_library, layout.dynamics_library}) {
    key_text.append("\n").append(file_stamp(lib));
  }
  key_text.append("\n").append(kVersion);
  const std::string key = hex(fnv1a(key_text)) + hex(fnv1a(key_text, 0x84222325cbf29ce4ULL));
  const fs::path entry = dir / (system_name + "-" + key.substr(0, 24));
  const CacheDirectory cache(dir, cache_size_limit(std::cerr));

  // Each try: the cache's entry if it is there, else a build published as that entry, unless
  // another process published the same build first (then its entry, at the next try).
  for (int attempt = 0;; ++attempt) {
    if (auto found = cached_simulator(entry, system_name)) return std::move(*found);
    std::error_code ec;
    fs::create_directories(dir, ec);
    // Built in a folder of its own, then renamed: no other process sees a build in progress,
    // and the entry appears whole; held from the start, so that no trim evicts it before the
    // caller has run it.
    const fs::path partial = partial_path(entry);
    fs::create_directory(partial, ec);
    auto lease = EntryLease::take(partial);
    if (ec || !lease) {
      throw BuildError("cannot create the build cache '" + partial.string() +
                       "': " + (ec ? ec.message() : std::string("it vanished")));
    }
    const fs::path source = partial / "network.cpp";
    {
      std::ofstream out(source, std::ios::binary | std::ios::trunc);
      out << cpp;
      out.close();
      if (!out) {
        fs::remove_all(partial, ec);
        throw BuildError("cannot write '" + source.string() + "'");
      }
    }
    const auto commands = build_commands(source, sections, partial / system_name, ".o");
    int status = 0;
    try {
      // The sections compile in parallel, one per core; then the link, which needs them all.
      const std::vector<std::vector<std::string>> compiles(commands.begin(), commands.end() - 1);
      const auto cores = static_cast<std::size_t>(std::thread::hardware_concurrency());
      for (int s : run_processes(compiles, cores)) status = status != 0 ? status : s;
      if (status == 0) status = run_process(commands.back());
    } catch (const ProcessError& e) {
      fs::remove_all(partial, ec);
      throw BuildError(std::string("cannot run the C++ compiler: ") + e.what());
    }
    for (std::size_t k = 0; sections > 1 && k < sections; ++k) {
      fs::remove(partial / ("section" + std::to_string(k) + ".o"), ec);
    }
    if (status != 0) {
      // Kept for the report (trimming deletes it after a day).
      throw BuildError("internal error: the generated C++ did not compile (status " +
                       std::to_string(status) + "); it is in " + source.string() +
                       ". Please report this as a bug in Dyson.");
    }
    std::uintmax_t bytes = 0;
    for (const fs::path& file : {source, partial / system_name}) {
      if (const auto size = fs::file_size(file, ec); !ec) bytes += size;
    }
    fs::rename(partial, entry, ec);
    if (!ec) {
      cache.added(entry, bytes);
      return {entry / system_name, false, std::move(*lease)};
    }
    std::error_code remove_ec;
    fs::remove_all(partial, remove_ec);
    if (attempt == 2) {
      throw BuildError("cannot move the simulator into the cache '" + entry.string() +
                       "': " + ec.message());
    }
    // A folder without the simulator (a crash of an older Dyson, which built in place) is in
    // the way: moved aside, to be replaced at the next try.
    if (!fs::is_regular_file(entry / system_name, remove_ec)) {
      const fs::path aside = partial_path(entry);
      if (fs::rename(entry, aside, remove_ec); !remove_ec) fs::remove_all(aside, remove_ec);
    }
  }
}

}  // namespace dyson::compiler
