#include "compiler/jit/kernel_abi.hpp"

#include "runtime/dnd_math.hpp"
#include "runtime/fox/unit.hpp"
#include "runtime/network.hpp"

namespace dyson::compiler::jit {

namespace {

KernelContext& context_of(void* context) {
  return *static_cast<KernelContext*>(context);
}

// Runs `f`, keeping the first exception in the context (see kernel_abi.hpp).
template <typename F>
auto guarded(void* context, F f) noexcept -> decltype(f()) {
  try {
    return f();
  } catch (...) {
    KernelContext& c = context_of(context);
    if (!c.error) c.error = std::current_exception();
    return decltype(f())();
  }
}

extern "C" {

// What the generated C++'s bind_parameters() does per parameter: the source's value (an
// override, or the default computed from the parameters bound before it), whole if int.
double dyson_jit_parameter(void* context, std::int32_t index, double default_value) {
  return guarded(context, [&] {
    const KernelContext& c = context_of(context);
    const ParameterBinding& p = c.parameters[index];
    const double value = c.source->real(p.name, default_value);
    return p.whole ? dyson::runtime::whole_parameter(p.name, value) : value;
  });
}

double dyson_jit_fox_output(void* context, std::int32_t unit, const double* inputs,
                            std::int32_t sample) {
  return guarded(context,
                 [&] { return context_of(context).units[unit]->output(inputs, sample != 0); });
}

void dyson_jit_fox_learn(void* context, std::int32_t unit, double error, std::int32_t gate) {
  guarded(context, [&] { context_of(context).units[unit]->learn(error, gate != 0); });
}

// A floating base's initial coordinates (dnd_math.hpp), as the generated initial_plant_state()
// computes them. Called, not inlined from the runtime's bitcode (runtime_bitcode.hpp) as the
// math is: it runs once per reset, and its body inlined into the kernel (a dozen libm calls and
// some eighty products and sums) made the hopper's compile 4% more instructions.
void dyson_jit_floating_base_state(double x, double y, double z, double roll, double pitch,
                                   double yaw, double vx, double vy, double vz, double* q,
                                   double* v) {
  dyson::runtime::floating_base_state(x, y, z, roll, pitch, yaw, vx, vy, vz, q, v);
}

}  // extern "C"

const Callback kCallbacks[] = {
    {"dyson_jit_parameter", reinterpret_cast<void*>(&dyson_jit_parameter)},
    {"dyson_jit_fox_output", reinterpret_cast<void*>(&dyson_jit_fox_output)},
    {"dyson_jit_fox_learn", reinterpret_cast<void*>(&dyson_jit_fox_learn)},
    {"dyson_jit_floating_base_state", reinterpret_cast<void*>(&dyson_jit_floating_base_state)},
};

}  // namespace

std::span<const Callback> kernel_callbacks() {
  return kCallbacks;
}

}  // namespace dyson::compiler::jit
