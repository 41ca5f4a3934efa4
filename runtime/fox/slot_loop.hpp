// The loop of slots.hpp, written once for a vector of 2 or 4 doubles (GCC's and Clang's
// generic vectors) and compiled once per instruction set, and the output's sum in the same order:
// in an unnamed namespace, so that each file including it (slots.cpp, slots_avx2.cpp,
// unit.cpp) keeps its own copy, compiled with its own flags.
#pragma once

#include <cstddef>
#include <cstring>

#include "runtime/fox/slots.hpp"

namespace dyson::runtime::fox {
namespace {

// A step's coefficients, in the callee.
struct SlotStep {
  SlotFilter filter;
  double shrink, rate, drive;
};

typedef double Pair __attribute__((vector_size(16)));

template <class Vector>
inline Vector splat(double x) {
  Vector v;
  for (std::size_t i = 0; i < sizeof v / sizeof x; ++i) v[i] = x;
  return v;
}
template <class Vector>
inline Vector load(const double* p) {
  Vector v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class Vector>
inline void store(double* p, Vector v) {
  std::memcpy(p, &v, sizeof v);
}

// One step's coefficients, each in every lane; held in locals, since the slots' stores (memcpy)
// could otherwise alias SlotStep and force a reload at every slot.
template <class Vector>
struct Coefficients {
  Vector shrink, dt, rate, drive, c, hc, gain_xi, gain_stage;
  explicit Coefficients(const SlotStep& k)
      : shrink(splat<Vector>(k.shrink)),
        dt(splat<Vector>(k.filter.dt)),
        rate(splat<Vector>(k.rate)),
        drive(splat<Vector>(k.drive)),
        c(splat<Vector>(k.filter.c)),
        hc(splat<Vector>(k.filter.hc)),
        gain_xi(splat<Vector>(k.filter.gain_xi)),
        gain_stage(splat<Vector>(k.filter.gain_stage)) {}
};

// Slots [i, i + lanes): each lane's arithmetic is the scalar one, term by term; the products
// m w go into the two-lane sum a pair at a time, in slot order.
template <class Vector, bool Overshoot, bool Driven, bool SecondOrder>
inline void train_lanes(const Slots& s, const Coefficients<Vector>& k, std::size_t i, Pair& sum) {
  const Vector m = load<Vector>(s.multiplicity + i);
  Vector w = load<Vector>(s.weight + i), xi = load<Vector>(s.xi + i);
  Vector stage = load<Vector>(s.stage + i);
  if constexpr (Overshoot) w -= k.shrink * m * k.dt;
  w += k.rate * xi;
  if constexpr (Driven) {
    const Vector um = m * k.drive;
    if constexpr (SecondOrder) {
      xi = k.c * xi + k.hc * stage + k.gain_xi * um;
      stage = k.c * stage + k.gain_stage * um;
    } else {
      xi = k.c * xi + k.gain_xi * um;
    }
  } else if constexpr (SecondOrder) {
    xi = k.c * xi + k.hc * stage;
    stage = k.c * stage;
  } else {
    xi = k.c * xi;
  }
  store(s.weight + i, w);
  store(s.xi + i, xi);
  if constexpr (SecondOrder) store(s.stage + i, stage);
  const Vector mw = m * w;
  if constexpr (sizeof(Vector) == sizeof(Pair)) {
    sum += mw;
  } else {
    sum += Pair{mw[0], mw[1]};
    sum += Pair{mw[2], mw[3]};
  }
}

// Four lanes at a time where Vector has four (the tail, two slots, in a Pair), else two.
template <class Vector, bool Overshoot, bool Driven, bool SecondOrder>
double train(const Slots& slots, const SlotStep& step) {
  constexpr std::size_t lanes = sizeof(Vector) / sizeof(double);
  const Slots s = slots;  // a local copy, which the slots' stores cannot alias
  const Coefficients<Vector> k(step);
  Pair sum = {0.0, 0.0};
  std::size_t i = 0;
  for (; i + lanes <= s.size; i += lanes)
    train_lanes<Vector, Overshoot, Driven, SecondOrder>(s, k, i, sum);
  if constexpr (lanes > 2) {
    if (i < s.size) {
      train_lanes<Pair, Overshoot, Driven, SecondOrder>(s, Coefficients<Pair>(step), i, sum);
    }
  }
  return sum[0] + sum[1];
}

// The instantiation for the terms that are exactly zero in this step.
template <class Vector>
double train_case(const Slots& s, const SlotStep& k, SlotCase which) {
  if (which.second_order) {
    if (which.overshoot)
      return which.driven ? train<Vector, true, true, true>(s, k)
                          : train<Vector, true, false, true>(s, k);
    return which.driven ? train<Vector, false, true, true>(s, k)
                        : train<Vector, false, false, true>(s, k);
  }
  if (which.overshoot)
    return which.driven ? train<Vector, true, true, false>(s, k)
                        : train<Vector, true, false, false>(s, k);
  return which.driven ? train<Vector, false, true, false>(s, k)
                      : train<Vector, false, false, false>(s, k);
}

// The sum of m w over the slots in train()'s order (two lanes, even and odd slots, then their sum).
inline double sum_slots(const Slots& s) {
  Pair sum = {0.0, 0.0};
  for (std::size_t i = 0; i < s.size; i += 2)
    sum += load<Pair>(s.multiplicity + i) * load<Pair>(s.weight + i);
  return sum[0] + sum[1];
}

}  // namespace
}  // namespace dyson::runtime::fox
