// Internal to compiler/jit/: machine code the JIT compiled, kept in the cache directory's JIT
// folder (beside `dyson build`'s simulators, driver/cache_directory.hpp) so that running an
// unchanged network again skips LLVM. An entry is one module's object file, named by a hash of the
// module's IR as generated (before optimisation), the compile settings, LLVM's version and the
// host CPU, so that an entry is only ever reused for the same code on the same kind of machine.
// The cache only saves time: an entry that cannot be written (a full disk, a read-only folder)
// or read back as an object file is as if it did not exist; one that the cache evicted (to keep
// to its bound, least recently used first) is compiled again.
#pragma once

#include "compiler/driver/cache_directory.hpp"

#include <llvm/ExecutionEngine/ObjectCache.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/MemoryBuffer.h>

#include <filesystem>
#include <memory>
#include <string>

namespace dyson::compiler::jit {

class ObjectCache final : public llvm::ObjectCache {
 public:
  // `directory`: the cache directory (entries go to its kJitFolder); `settings`: what else
  // decides the code (optimisation level, ...).
  ObjectCache(std::filesystem::path directory, std::string settings);

  // The key of `module`, which becomes its identifier (the compiler hands it back below).
  std::string key(llvm::Module& module) const;
  // The object file cached under `key` (marked as used), or null.
  std::unique_ptr<llvm::MemoryBuffer> find(const std::string& key) const;

  // llvm::ObjectCache, called by the compile threads: an object compiled from a module with a
  // key is stored under it (atomically: written beside, then renamed), which may trim the cache.
  void notifyObjectCompiled(const llvm::Module* module, llvm::MemoryBufferRef object) override;
  // Lookups go through find(), before a module is added.
  std::unique_ptr<llvm::MemoryBuffer> getObject(const llvm::Module*) override { return nullptr; }

 private:
  CacheDirectory cache_;
  std::filesystem::path folder_;  // the JIT's, in cache_
  std::string settings_;
};

}  // namespace dyson::compiler::jit
