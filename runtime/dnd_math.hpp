// The few DND functions that <cmath> lacks, inline for generated code.
#pragma once

#include <cmath>
#include <string>

#include "runtime/run_error.hpp"

namespace dyson::runtime {

// The thesis' sgn (eq. 7.3): +1 or -1, never 0, so that `k * sgn(speed)` keeps its magnitude
// when the speed is exactly zero.
inline double sgn(double x) {
  return x < 0.0 ? -1.0 : 1.0;
}

// The mathematical sign: -1, 0 or +1.
inline double sign(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

inline double clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

// The value of an int parameter (bind_parameters() only): a real never silently becomes an int,
// so `--set n=2.5` is refused, and so is a whole number beyond a double's exact range.
inline double whole_parameter(const char* name, double value) {
  if (value != std::trunc(value) || std::fabs(value) > 9007199254740992.0) {
    throw RunError(std::string("parameter '") + name + "' is an int, but " + std::to_string(value) +
                   " is not a whole number (within 2^53)");
  }
  return value;
}

}  // namespace dyson::runtime
