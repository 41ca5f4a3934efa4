// A flat network compiled in process (issue 17): the same `dyson::runtime::Network` that the
// generated C++ class implements, with its values in flat arrays (network_layout.hpp) and its
// computations in kernels that LLVM compiles for the host (network_kernels.hpp), so that the
// runtime drives either path the same way and gets the same bits.
#pragma once

#include "compiler/ir/network.hpp"
#include "runtime/network.hpp"

#include <filesystem>
#include <memory>

namespace dyson::compiler::jit {

struct JitNetworkOptions {
  // Where compiled code is cached (object_cache.hpp); empty: not cached.
  std::filesystem::path cache_directory;
  // Compile threads; -1: one per core (up to 8); 0: the calling thread only.
  int threads = -1;
};

// Compiles `network` (which need not outlive the result). Throws JitError when LLVM fails:
// a bug in Dyson, which the caller reports (or answers by building ahead of time).
std::unique_ptr<runtime::Network> make_jit_network(const ir::Network& network,
                                                   const JitNetworkOptions& options = {});

}  // namespace dyson::compiler::jit
