// Internal to compiler/jit/: a flat network's kernels as LLVM IR, one function per member of the
// generated C++ class that computes something (codegen/cpp_emitter), doing what it does in the
// same order: every statement the C++ emitter writes is one statement here, reading and writing
// the slots of network_layout.hpp instead of fields, so that both paths compute the same bits.
// The kernels' signature and callbacks: kernel_abi.hpp.
#pragma once

#include "compiler/ir/network.hpp"
#include "compiler/jit/network_layout.hpp"

#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>

#include <memory>
#include <vector>

namespace dyson::compiler::jit {

// The kernels' symbols (their ABI; each kernel is defined as NETWORK.KERNEL, e.g.
// "Hopper.evaluate", which profilers show, and exported under this name too). bind:
// bind_parameters(); fox_settings writes, per FOX unit in order, each input's min, max and
// resolution and then each setting's value, as doubles, into `out`.
namespace kernel {
inline constexpr const char* bind = "dyson_kernel_bind";
inline constexpr const char* initial_state = "dyson_kernel_initial_state";
inline constexpr const char* initial_plant_state = "dyson_kernel_initial_plant_state";
inline constexpr const char* evaluate = "dyson_kernel_evaluate";
inline constexpr const char* derivatives = "dyson_kernel_derivatives";
inline constexpr const char* zero_crossings = "dyson_kernel_zero_crossings";
inline constexpr const char* time_rates = "dyson_kernel_time_rates";
inline constexpr const char* fox_settings = "dyson_kernel_fox_settings";
inline constexpr const char* reset = "dyson_kernel_reset";
inline constexpr const char* update = "dyson_kernel_update";
}  // namespace kernel

struct KernelModule {
  std::unique_ptr<llvm::LLVMContext> context;
  std::unique_ptr<llvm::Module> module;
};

struct NetworkKernels {
  std::vector<KernelModule> modules;  // the kernels are in the first
  // Every function the modules define: looked up at once, so that all modules compile at once
  // (a module whose functions are only called from another would wait for it).
  std::vector<std::string> functions;
  std::size_t nodes = 0;  // expression nodes: the network's size, which compile time follows
};

// Every kernel above, for any network (a kernel with nothing to do is empty). A long kernel is
// cut into parts, functions called in order, dealt to `shards` modules in turn, so that
// several threads can compile them.
NetworkKernels network_kernels(const ir::Network& network, const NetworkLayout& layout, int shards);

}  // namespace dyson::compiler::jit
