// One step of a FOX unit's addressed weights, held in n_a contiguous slots (docs/fox.md,
// "Implementation"): train each with xi_k, advance its eligibility filter, and add up the next
// output. Two builds of the same loop, a portable one (SSE2's two lanes on x86-64) and, on x86-64,
// an AVX2 one (four lanes) chosen at run time: both do the same IEEE operations on each slot in
// the same order, and sum in the same order, so that results do not depend on the CPU.
#pragma once

#include <cstddef>

namespace dyson::runtime::fox {

// The slots' arrays (structure of arrays), `size` of them, an even number. A slot holding no
// weight has multiplicity and state 0.
struct Slots {
  double* weight;
  double* xi;
  double* stage;
  double* multiplicity;  // read only, by the step
  std::size_t size;
};

// The coefficients fixed for a unit's life: w -= shrink m dt (overshoot learning), w += rate xi,
// then the filter with the drive m u: xi' = c xi + hc s + gain_xi m u, s' = c s + gain_stage m u.
// Kept in the unit (not rebuilt each step) and the step's shrink, rate and drive passed in
// registers: a struct written just before the call would be read back wider than it was
// written, which store-to-load forwarding does not serve.
struct SlotFilter {
  double dt, c, hc, gain_xi, gain_stage;
};

// Which terms are not exactly zero (they are skipped when they are): overshoot (the output is
// clamped), driven (the gate is open), and whether the profile has a second stage.
struct SlotCase {
  bool overshoot;
  bool driven;
  bool second_order;
};

// Trains and advances every slot; returns the sum of m w over the slots, in two lanes (even and
// odd slots, in order) and then their sum: the order FoxUnit's output sums in.
using SlotKernel = double (*)(const Slots&, const SlotFilter&, double shrink, double rate,
                              double drive, SlotCase);
double train_slots_portable(const Slots& slots, const SlotFilter& filter, double shrink,
                            double rate, double drive, SlotCase which);
#if defined(DYSON_FOX_AVX2)
// Requires a CPU with AVX2 (see slot_kernel()).
double train_slots_avx2(const Slots& slots, const SlotFilter& filter, double shrink, double rate,
                        double drive, SlotCase which);
#endif
// The fastest of them this CPU runs.
SlotKernel slot_kernel();

}  // namespace dyson::runtime::fox
