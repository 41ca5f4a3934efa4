// An in-process compiler of LLVM IR to machine code (LLVM 14's ORC LLJIT), for the JIT path of
// issue 17: modules built by the JIT's code generators are optimised, compiled for the host and
// linked against the running process (libm, and the runtime's C ABI in runtime/dnd_abi.hpp), so
// that generated kernels call the very functions the ahead-of-time simulator calls. No LLVM type
// appears here: callers outside compiler/jit/ see only symbol addresses and JitError.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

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

class JitEngine {
 public:
  // Targets the host; throws JitError if LLVM cannot.
  JitEngine();
  ~JitEngine();
  JitEngine(const JitEngine&) = delete;
  JitEngine& operator=(const JitEngine&) = delete;

  // Verifies `module`, optimises it (LLVM's -O2 pipeline: no fast-math, so no contraction of
  // a * b + c into an FMA) and adds it; its functions are compiled at their first lookup.
  void add(std::unique_ptr<llvm::Module> module, std::unique_ptr<llvm::LLVMContext> context);
  // Makes `name` resolve to `address` in modules added later (a callback that the process
  // does not export).
  void define(const std::string& name, void* address);
  // The address of a function of an added module; throws JitError if there is none.
  void* lookup(const std::string& name);

  template <typename F>
  F* function(const std::string& name) {
    return reinterpret_cast<F*>(lookup(name));
  }

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace dyson::compiler::jit
