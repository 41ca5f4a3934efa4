// The few DND functions that <cmath> lacks, inline for generated code.
#pragma once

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

}  // namespace dyson::runtime
