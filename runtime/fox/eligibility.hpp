// The eligibility profile of a FOX weight (docs/fox.md, "Eligibility"): the weight's activity
// times the gate drives a linear filter whose impulse response is the profile. Second order
// (thesis chapter 7: "second order critically damped", defined by t_max): two cascaded
// first-order stages with time constant t_max, impulse response (t / t_max^2) exp(-t / t_max),
// peak at t_max, unit area. First order: one stage, impulse response exp(-t / tau) / tau.
// Discretised exactly for a drive held constant over each step of dt (zero-order hold).
#pragma once

#include <cmath>
#include <cstdint>

namespace dyson::runtime::fox {

enum class EligibilityProfile : std::uint8_t { second_order, first_order };

// One weight's filter state: the first stage and the eligibility xi (the filter's output).
// A first-order profile keeps `stage` at zero.
struct EligibilityState {
  double stage = 0.0;
  double xi = 0.0;
};

class EligibilityFilter {
 public:
  // time_constant: t_max (second order) or tau (first order), in s; dt: the step, in s.
  EligibilityFilter(EligibilityProfile profile, double time_constant, double dt)
      : second_order_(profile == EligibilityProfile::second_order),
        c_(std::exp(-dt / time_constant)),
        h_(dt / time_constant),
        drive_gain_xi_(second_order_ ? 1.0 - c_ - h_ * c_ : 1.0 - c_) {}

  // One step of dt with the drive u held over it:
  //   second order: xi' = c xi + h c s + (1 - c - h c) u,  s' = c s + (1 - c) u
  //   first order:  xi' = c xi + (1 - c) u
  // with c = exp(-dt / T) and h = dt / T (the exact solution of T s. = u - s, T xi. = s - xi).
  // (FoxUnit's slots do the same two at a time: keep them in step.)
  void advance(EligibilityState& e, double u) const {
    if (second_order_) {
      e.xi = c_ * e.xi + h_ * c_ * e.stage + drive_gain_xi_ * u;
      e.stage = c_ * e.stage + (1.0 - c_) * u;
    } else {
      e.xi = c_ * e.xi + drive_gain_xi_ * u;
    }
  }

  // n steps without drive, in closed form given c^n: xi <- c^n (xi + n h s), s <- c^n s.
  void decay(EligibilityState& e, std::int64_t n, double c_pow_n) const {
    e.xi = c_pow_n * (e.xi + static_cast<double>(n) * h_ * e.stage);
    e.stage *= c_pow_n;
  }

  bool second_order() const { return second_order_; }
  double c() const { return c_; }                          // exp(-dt / T)
  double h() const { return h_; }                          // dt / T
  double drive_gain_xi() const { return drive_gain_xi_; }  // 1 - c - h c (first order: 1 - c)

 private:
  bool second_order_;
  double c_;
  double h_;
  double drive_gain_xi_;
};

}  // namespace dyson::runtime::fox
