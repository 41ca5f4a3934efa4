// Internal to compiler/jit/: the calling convention between a JitNetwork (C++) and the kernels
// the JIT compiles for it (network_kernels), and the C functions the kernels call back.
//
// Every kernel has one signature, so that a kernel of any size can be split into parts that
// pass their arguments on unchanged. A kernel reads and writes the network's two arrays of
// values (network_layout.hpp), the crossings' forced values, and what the runtime passes: time,
// the continuous states, the plant's sensors and efforts, an output array (the derivatives, the
// zero crossings, ...) and a KernelContext for the callbacks. Arguments a kernel does not read
// may be null. It returns update()'s `changed`, else 0.
//
// Callbacks never throw into JIT-compiled frames, which have no unwind tables the C++ runtime
// could rely on: an exception is caught, kept in the context, and rethrown by the JitNetwork
// once the kernel has returned (the kernel finishes its run with a 0 in its place).
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>

namespace dyson::runtime {
class ParameterSource;
namespace fox {
class FoxUnit;
}
}  // namespace dyson::runtime

namespace dyson::compiler::jit {

using Kernel = std::int32_t(double* reals, bool* bools, const std::int32_t* crossing, double t,
                            double* x, const double* q, const double* v, double* tau,
                            const double* measurements, double* out, void* context);

// A parameter as bind_parameters() asks the ParameterSource for it.
struct ParameterBinding {
  const char* name;  // qualified DND name
  bool whole;        // an int parameter: a value that is not whole is refused
};

struct KernelContext {
  // bind_parameters() only.
  dyson::runtime::ParameterSource* source = nullptr;
  const ParameterBinding* parameters = nullptr;
  // update() only: the FOX units, by index.
  dyson::runtime::fox::FoxUnit* const* units = nullptr;  // update() only
  std::exception_ptr error;
};

// The symbols kernels call, with their addresses for the JIT (jit_engine's define()).
struct Callback {
  const char* name;
  void* address;
};
std::span<const Callback> kernel_callbacks();

}  // namespace dyson::compiler::jit
