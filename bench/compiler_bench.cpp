// The compiler's speed (issue 4): DND to C++ for generated networks of 2,200, 7,300 and 22,000
// blocks (flat signals), to show the growth is linear (the ns/block counter should stay flat),
// and `dyson build` (g++ -O2 and the link) of the 22,000-block output, against Faust's anchors
// (0.30 s for 2,200 nodes, 10.8 s for 22,000; g++ 50 s on its 28,000-line output). The baseline in
// the same run is the smallest size: compare the `s_per_block` counters (seconds per block) across
// the three sizes.
#include "bench/chain_network.hpp"
#include "compiler/codegen/cpp_sections.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/process.hpp"
#include "compiler/driver/simulator_build.hpp"
#include "compiler/driver/toolchain_layout.hpp"
#include "compiler/toolchain_paths.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {

namespace fs = std::filesystem;

using dyson::bench::make_chain_network;

struct Compiled {
  std::string cpp;
  std::size_t signals = 0;
};

Compiled compile(const fs::path& file) {
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  if (!c.load(file) || !c.check()) throw std::runtime_error("the generated DND did not check");
  auto network = c.network();
  if (!network) throw std::runtime_error("the generated DND did not elaborate");
  return {c.emit(*network), network->signals.size()};
}

// Parse, check, elaborate, schedule and emit: the whole `dyson emit`, in process.
void BM_DndToCpp(benchmark::State& state) {
  const int blocks = static_cast<int>(state.range(0));
  const fs::path file = make_chain_network(blocks);
  std::size_t signals = 0;
  for (auto _ : state) {
    Compiled c = compile(file);
    signals = c.signals;
    benchmark::DoNotOptimize(c.cpp.data());
  }
  state.counters["blocks"] = static_cast<double>(signals);
  state.counters["s_per_block"] = benchmark::Counter(
      static_cast<double>(signals),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DndToCpp)->Arg(2200)->Arg(7300)->Arg(22000)->Unit(benchmark::kMillisecond);

// `dyson build` of the 22,000-block network, wall time: exactly what it runs (its sections
// compiled in parallel, one per core, with the generated-code flags, then the link), into a fresh
// cache each time. This is the goal's figure.
void BM_DysonBuild(benchmark::State& state) {
  const fs::path file = make_chain_network(static_cast<int>(state.range(0)));
  const Compiled c = compile(file);
  const fs::path cache = fs::temp_directory_path() / "dyson_bench_cache";
  setenv("DYSON_CACHE_DIR", cache.c_str(), 1);
  for (auto _ : state) {
    fs::remove_all(cache);
    const auto build = dyson::compiler::build_simulator(c.cpp, "chain");
    if (build.reused) state.SkipWithError("the build was not fresh");
  }
  fs::remove_all(cache);
  state.counters["sections"] = static_cast<double>(dyson::compiler::codegen::section_count(c.cpp));
}
BENCHMARK(BM_DysonBuild)->Arg(22000)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// For comparison, one g++ -c of the whole generated file as a single translation unit (the file
// compiled without DYSON_SECTION defines everything), with the same flags, wall time.
void BM_GppOnGeneratedOneUnit(benchmark::State& state) {
  const fs::path file = make_chain_network(static_cast<int>(state.range(0)));
  const Compiled c = compile(file);
  const fs::path source = fs::temp_directory_path() / "dyson_bench_generated.cpp";
  std::ofstream(source) << c.cpp;
  std::size_t lines = 0;
  for (char ch : c.cpp) lines += ch == '\n';
  for (auto _ : state) {
    std::vector<std::string> command{dyson::compiler::kCxxCompiler, "-std=c++20"};
    for (const char* flag : dyson::compiler::kGeneratedCodeFlags) command.emplace_back(flag);
    command.insert(
        command.end(),
        {"-w", "-c", "-I" + dyson::compiler::toolchain_layout().include_directory.string(),
         source.string(), "-o", (fs::temp_directory_path() / "dyson_bench_generated.o").string()});
    const int status = dyson::compiler::run_process(command);
    if (status != 0) state.SkipWithError("g++ failed on the generated code");
  }
  state.counters["lines"] = static_cast<double>(lines);
}
BENCHMARK(BM_GppOnGeneratedOneUnit)
    ->Arg(22000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
