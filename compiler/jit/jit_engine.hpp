// An in-process compiler of LLVM IR to machine code (LLVM 14's ORC LLJIT), for the JIT path of
// issue 17: modules built by the JIT's code generators are optimised, compiled for the host and
// linked against the running process (libm), so that generated kernels call the very functions
// the ahead-of-time simulator calls; the runtime's own functions (runtime/dnd_abi.hpp) are linked
// into each module from their bitcode and inlined, as g++ inlines them (runtime_bitcode.hpp).
// Modules (each with a context of its own) are optimised and compiled on a pool of threads, one
// module per task, when their symbols are first looked up. No LLVM type appears here but the module
// and its context: callers outside compiler/jit/ see only symbol addresses and JitError.
#pragma once

#include "compiler/jit/profiler_listener.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace llvm {
class LLVMContext;
class Module;
}  // namespace llvm

namespace dyson::compiler::jit {

// A JIT failure: LLVM's own message, with what was being done. An internal error, never a crash.
class JitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JitSettings {
  // Optimised: LLVM's -O2 pipeline and full instruction selection and scheduling. Otherwise a
  // quick compile: early CSE and instcombine, and LLVM's fast instruction selector and
  // register allocator.
  bool optimised = true;
  int threads = 1;  // compile threads; 0 compiles on the calling thread
  // Where compiled modules are kept and found again (object_cache.hpp); empty: nowhere.
  std::filesystem::path cache_directory;
  // Which profilers are told where the compiled functions are and what they are called
  // (profiler_listener.hpp); by default what $DYSON_JIT_PROFILE asks for, usually none.
  JitProfiling profiling = JitProfiling::from_environment();
};

class JitEngine {
 public:
  // Targets the host; throws JitError if LLVM cannot.
  explicit JitEngine(const JitSettings& settings = {});
  ~JitEngine();
  JitEngine(const JitEngine&) = delete;
  JitEngine& operator=(const JitEngine&) = delete;

  // What is being compiled ("system 'Hopper' (hopper.dnd:12)"), for the message of an error
  // LLVM cannot return: it then prints that as an internal error and exits with status 2.
  static void set_subject(const std::string& what);
  // Makes `name` resolve to `address` in modules added later (a callback that the process
  // does not export).
  void define(const std::string& name, void* address);
  // Verifies `module` and adds it; it is optimised (without fast-math, so no contraction of
  // a * b + c into an FMA) and compiled when a symbol of it is first looked up. With a cache, a
  // module compiled before is loaded from it instead. The module's aliases are defined in the
  // JIT rather than in the code (each function keeps one name, for profilers).
  void add(std::unique_ptr<llvm::Module> module, std::unique_ptr<llvm::LLVMContext> context);
  // The addresses of functions of added modules, in order (a name may come twice), compiled
  // together (on the pool's threads); throws JitError if one is missing or does not compile.
  std::vector<void*> lookup(const std::vector<std::string>& names);
  // How many added modules came from the cache.
  int cached_modules() const;
  void* lookup(const std::string& name) { return lookup(std::vector<std::string>{name}).front(); }

  template <typename F>
  F* function(const std::string& name) {
    return reinterpret_cast<F*>(lookup(name));
  }

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace dyson::compiler::jit
