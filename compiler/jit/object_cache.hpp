// Internal to compiler/jit/: machine code the JIT compiled, kept in the cache directory (as
// `dyson build` keeps simulators, driver/simulator_build.hpp) so that running an unchanged
// network again skips LLVM. An entry is one module's object file, named by a hash of the
// module's IR as generated (before optimisation), the compile settings, LLVM's version and the
// host CPU, so that an entry is only ever reused for the same code on the same kind of machine.
// The cache only saves time: an entry that cannot be written (a full disk, a read-only folder)
// or read back as an object file is as if it did not exist.
#pragma once

#include <llvm/ExecutionEngine/ObjectCache.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/MemoryBuffer.h>

#include <filesystem>
#include <memory>
#include <string>

namespace dyson::compiler::jit {

class ObjectCache final : public llvm::ObjectCache {
 public:
  // `settings`: what else decides the code (optimisation level, ...).
  ObjectCache(std::filesystem::path directory, std::string settings);

  // The key of `module`, which becomes its identifier (the compiler hands it back below).
  std::string key(llvm::Module& module) const;
  // The object file cached under `key`, or null.
  std::unique_ptr<llvm::MemoryBuffer> find(const std::string& key) const;

  // llvm::ObjectCache, called by the compile threads: an object compiled from a module with a
  // key is stored under it (atomically: written beside, then renamed).
  void notifyObjectCompiled(const llvm::Module* module, llvm::MemoryBufferRef object) override;
  // Lookups go through find(), before a module is added.
  std::unique_ptr<llvm::MemoryBuffer> getObject(const llvm::Module*) override { return nullptr; }

 private:
  std::filesystem::path directory_;
  std::string settings_;
};

}  // namespace dyson::compiler::jit
