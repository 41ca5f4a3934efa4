#include "runtime/fox/slots.hpp"

#include "runtime/fox/slot_loop.hpp"

namespace dyson::runtime::fox {

double train_slots_portable(const Slots& slots, const SlotFilter& filter, double shrink,
                            double rate, double drive, SlotCase which) {
  return train_case<Pair>(slots, {filter, shrink, rate, drive}, which);
}

SlotKernel slot_kernel() {
#if defined(DYSON_FOX_AVX2)
  // The default build is baseline x86-64: the AVX2 loop runs only where the CPU has it.
  if (__builtin_cpu_supports("avx2")) return train_slots_avx2;
#endif
  return train_slots_portable;
}

}  // namespace dyson::runtime::fox
