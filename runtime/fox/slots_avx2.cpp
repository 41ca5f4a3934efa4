// Compiled with -mavx2 -ffp-contract=off (runtime/CMakeLists.txt): no FMA contraction, so that
// each lane rounds as the portable loop does.
#include "runtime/fox/slot_loop.hpp"
#include "runtime/fox/slots.hpp"

namespace dyson::runtime::fox {
namespace {
typedef double Quad __attribute__((vector_size(32)));
}  // namespace

double train_slots_avx2(const Slots& slots, const SlotFilter& filter, double shrink, double rate,
                        double drive, SlotCase which) {
  return train_case<Quad>(slots, {filter, shrink, rate, drive}, which);
}

}  // namespace dyson::runtime::fox
