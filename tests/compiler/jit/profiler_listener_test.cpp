// The JIT's code as a profiler sees it (compiler/jit/profiler_listener.hpp): with perf's map asked
// for, /tmp/perf-<pid>.map names every function of the hopper's kernels ("Hopper.evaluate") and
// of a long kernel's parts ("Chain.evaluate.part2") at the address the JIT runs it from, inside
// executable memory, whether the code was compiled or loaded from the cache; through `dyson run`
// as a user asks for it with $DYSON_JIT_PROFILE; and without the variable no map is written.
#include "compiler/driver/compilation.hpp"
#include "compiler/jit/jit_engine.hpp"
#include "compiler/jit/kernel_abi.hpp"
#include "compiler/jit/network_kernels.hpp"
#include "compiler/jit/network_layout.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace jit = dyson::compiler::jit;

const fs::path kHopper = fs::path(DYSON_SOURCE_DIR) / "examples/hopper/hopper.dnd";

fs::path perf_map(pid_t pid) {
  return "/tmp/perf-" + std::to_string(pid) + ".map";
}

struct Range {
  std::uint64_t start = 0;
  std::uint64_t size = 0;
};

// The map's ranges by name (a name written twice, by a later engine, at its latest range).
std::map<std::string, Range> read_perf_map(const fs::path& path) {
  std::map<std::string, Range> ranges;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    Range r;
    std::string name;
    fields >> std::hex >> r.start >> r.size;
    std::getline(fields >> std::ws, name);
    EXPECT_FALSE(name.empty()) << "not a perf map line: '" << line << "'";
    ranges[name] = r;
  }
  return ranges;
}

// Whether [start, start + size) lies in one executable mapping of this process.
bool in_executable_memory(const Range& r) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    std::istringstream fields(line);
    std::uint64_t low = 0, high = 0;
    char dash = 0;
    std::string permissions;
    fields >> std::hex >> low >> dash >> high >> permissions;
    if (permissions.size() >= 3 && permissions[2] == 'x' && low <= r.start &&
        r.start + r.size <= high) {
      return true;
    }
  }
  return false;
}

// The flat network of `file`'s system, with the compilation it points into.
struct LoadedNetwork {
  explicit LoadedNetwork(const fs::path& file) {
    EXPECT_TRUE(compilation.load(file) && compilation.check()) << file;
    network = compilation.network();
    if (!network) throw std::runtime_error("no network in " + file.string());
  }
  dyson::compiler::Compilation compilation{{dyson::compiler::default_library_path(), ""}};
  std::optional<dyson::compiler::ir::Network> network;
};

// An engine with a network's kernels added and compiled (or loaded), telling perf's map.
struct KernelEngine {
  KernelEngine(const dyson::compiler::ir::Network& network, const fs::path& cache) {
    jit::JitSettings settings;
    settings.threads = 0;
    settings.cache_directory = cache;
    settings.profiling.perf_map = true;
    engine = std::make_unique<jit::JitEngine>(settings);
    for (const auto& c : jit::kernel_callbacks()) engine->define(c.name, c.address);
    const jit::NetworkLayout layout(network);
    auto kernels = jit::network_kernels(network, layout, 2);  // parts in two modules
    functions = kernels.functions;
    for (auto& m : kernels.modules) engine->add(std::move(m.module), std::move(m.context));
    const auto addresses = engine->lookup(functions);
    for (std::size_t k = 0; k < functions.size(); ++k) {
      address[functions[k]] = reinterpret_cast<std::uint64_t>(addresses[k]);
    }
    for (const char* name : kAbiNames) {
      abi[name] = reinterpret_cast<std::uint64_t>(engine->lookup(name));
    }
  }
  static constexpr const char* kAbiNames[] = {
      jit::kernel::bind,       jit::kernel::initial_state, jit::kernel::initial_plant_state,
      jit::kernel::evaluate,   jit::kernel::derivatives,   jit::kernel::zero_crossings,
      jit::kernel::time_rates, jit::kernel::fox_settings,  jit::kernel::reset,
      jit::kernel::update};
  std::unique_ptr<jit::JitEngine> engine;
  std::vector<std::string> functions;            // every function the modules define
  std::map<std::string, std::uint64_t> address;  // of each
  std::map<std::string, std::uint64_t> abi;      // of each kernel's ABI name
};

// That the map names each of `e`'s functions where it runs, each kernel by the network's name.
void expect_named(const KernelEngine& e, const std::string& network) {
  const auto ranges = read_perf_map(perf_map(::getpid()));
  for (const auto& name : e.functions) {
    SCOPED_TRACE(name);
    const auto found = ranges.find(name);
    ASSERT_NE(found, ranges.end()) << "not in the map";
    EXPECT_EQ(found->second.start, e.address.at(name));
    EXPECT_GT(found->second.size, 0u);
    EXPECT_LT(found->second.size, 1u << 20);
    EXPECT_TRUE(in_executable_memory(found->second));
  }
  // Each kernel's ABI name runs the function the map names by the network and the kernel
  // (dyson_kernel_evaluate: Hopper.evaluate), and is not a line of its own.
  for (const auto& [abi_name, address] : e.abi) {
    const std::string name = network + "." + abi_name.substr(std::string("dyson_kernel_").size());
    SCOPED_TRACE(name);
    ASSERT_TRUE(ranges.count(name)) << "not in the map";
    EXPECT_EQ(ranges.at(name).start, address);
    EXPECT_FALSE(ranges.count(abi_name));
  }
}

TEST(PerfMap, NamesEveryFunctionOfTheHopperWhereItRunsCompiledOrCached) {
  const LoadedNetwork hopper(kHopper);
  const auto& network = *hopper.network;
  const fs::path cache = fs::path(DYSON_TEST_WORK_DIR) / "perf_map_cache";
  fs::remove_all(cache);
  const KernelEngine compiled(network, cache);
  ASSERT_EQ(compiled.engine->cached_modules(), 0);
  expect_named(compiled, "Hopper");
  // Beside the first (so at other addresses), from the cache the first filled.
  const KernelEngine cached(network, cache);
  EXPECT_GT(cached.engine->cached_modules(), 0);
  EXPECT_NE(cached.abi.at(jit::kernel::evaluate), compiled.abi.at(jit::kernel::evaluate));
  expect_named(cached, "Hopper");
  fs::remove(perf_map(::getpid()));
  fs::remove_all(cache);
}

// A long kernel's parts (network_kernels.hpp cuts at 512 statements): Chain.evaluate.part0, ...
TEST(PerfMap, NamesThePartsOfALongKernel) {
  const fs::path file = fs::path(DYSON_TEST_WORK_DIR) / "perf_map_chain.dnd";
  fs::create_directories(file.parent_path());
  const int n = 1100;
  std::string text = "system Chain(a: real = 1) {\n  output x: real = s" + std::to_string(n - 1) +
                     ";\n  signal s0: real = a;\n";
  for (int i = 1; i < n; ++i) {
    text += "  signal s" + std::to_string(i) + ": real = s" + std::to_string(i - 1) + " + 1;\n";
  }
  std::ofstream(file) << text << "}\n";
  const LoadedNetwork loaded(file);
  const KernelEngine chain(*loaded.network, {});
  for (const char* part :
       {"Chain.evaluate.part0", "Chain.evaluate.part1", "Chain.evaluate.part2"}) {
    EXPECT_TRUE(chain.address.count(part)) << part << " is not a function of the kernels";
  }
  expect_named(chain, "Chain");
  fs::remove(perf_map(::getpid()));
  fs::remove(file);
}

// `dyson run` of the hopper from the source folder, with $DYSON_JIT_PROFILE set to `profile`
// (unset if empty); returns its pid, once it has exited with status 0.
pid_t run_hopper(const std::string& profile) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    if (entry.rfind("DYSON_JIT_PROFILE=", 0) != 0 && entry.rfind("DYSON_CACHE_DIR=", 0) != 0) {
      env.push_back(entry);
    }
  }
  env.push_back(std::string("DYSON_CACHE_DIR=") + DYSON_TEST_CACHE_DIR);
  if (!profile.empty()) env.push_back("DYSON_JIT_PROFILE=" + profile);
  std::vector<std::string> args{DYSON_EXECUTABLE, "run", kHopper.string(), "--until", "0.1"};
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    if (::chdir(DYSON_SOURCE_DIR) != 0) ::_exit(127);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "dyson run failed: " << status;
  return pid;
}

TEST(PerfMap, DysonRunWritesOneWhenAskedAndOnlyThen) {
  const auto started = fs::file_time_type::clock::now();
  const pid_t asked = run_hopper("perf");
  const auto ranges = read_perf_map(perf_map(asked));
  ASSERT_TRUE(ranges.count("Hopper.evaluate")) << "no map, or the hopper's kernel is not in it";
  for (const auto& [name, range] : ranges) {
    EXPECT_GT(range.start, 0u) << name;
    EXPECT_GT(range.size, 0u) << name;
  }
  fs::remove(perf_map(asked));

  const pid_t not_asked = run_hopper("");
  const fs::path map = perf_map(not_asked);
  // A map of that pid, if any, is another process's, from before this run.
  EXPECT_TRUE(!fs::exists(map) || fs::last_write_time(map) < started) << map;
}

}  // namespace
