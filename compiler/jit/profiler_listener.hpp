// Internal to compiler/jit/: telling a profiler or a debugger where the JIT put a network's
// functions and what they are called, so that `perf report` and gdb's backtraces show
// `Hopper.evaluate.part3` (network_kernels.hpp's names) instead of bare addresses. Asked for with
// $DYSON_JIT_PROFILE (docs/jit.md): `perf` writes /tmp/perf-<pid>.map, the symbol map perf reads
// for code outside any file; `gdb` registers each object with gdb's JIT interface; `all` does
// both. Unset, no listener is registered and nothing is spent. Objects loaded from the cache are
// named as compiled ones are: both go through the object linking layer, where the listeners sit.
#pragma once

namespace llvm::orc {
class LLJIT;
}  // namespace llvm::orc

namespace dyson::compiler::jit {

struct JitProfiling {
  bool perf_map = false;
  bool gdb = false;

  // What $DYSON_JIT_PROFILE asks for: a comma-separated list of `perf`, `gdb` and `all`. An
  // unknown word asks for nothing, with a warning on stderr (once per process): a profiler's
  // aid does not stop a run.
  static JitProfiling from_environment();
};

// Registers the listeners `profiling` asks for on `jit`'s object linking layer, before any
// object is loaded. The listeners live as long as the process: code is named until it exits.
void attach_profilers(llvm::orc::LLJIT& jit, const JitProfiling& profiling);

}  // namespace dyson::compiler::jit
