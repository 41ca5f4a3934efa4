// The generated networks of the compile-time benchmarks (compiler_bench, jit_bench): chains of
// a ten-signal stage, written to a DND file of about `blocks` flat signals.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace dyson::bench {

// One stage: 10 flat signals (ports included), an integrator, a discrete block, comparisons.
inline constexpr const char* kStage = R"(module Stage(k: real = 0.5) {
  input u: real;
  input fb: real;
  signal e: real = u - fb;
  signal p: real = k * e;
  signal i: real = integrate(e, init = 0);
  signal d: real = 0.1 * (e - pre(e));
  signal s: real = clamp(p + 0.2 * i + d, -1, 1);
  signal big: bool = abs(s) > 0.5;
  output y: real = if big then s * 0.9 else s;
  output z: real = sin(y) + cos(e);
}
)";

inline constexpr int kSignalsPerStage = 10;

// A chain of stages, each fed by the one before: a network of about `blocks` flat signals.
inline std::filesystem::path make_chain_network(int blocks) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("dyson_bench_" + std::to_string(blocks) + ".dnd");
  std::ofstream out(path);
  out << kStage << "\nsystem Chain(level: real = 1) {\n";
  const int stages = blocks / kSignalsPerStage;
  for (int n = 0; n < stages; ++n) {
    const std::string prev = n == 0 ? "" : "s" + std::to_string(n - 1);
    out << "  instance s" << n << " = Stage(k = 0.5)(" << (n == 0 ? "level" : prev + ".y") << ", "
        << (n == 0 ? "0" : prev + ".z") << ");\n";
  }
  out << "  output last: real = s" << stages - 1 << ".y;\n}\n";
  return path;
}

}  // namespace dyson::bench
