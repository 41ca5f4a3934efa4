// The few DND functions that <cmath> lacks, inline for generated code.
#pragma once

#include <cmath>
#include <numbers>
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

// An angle wrapped to (-pi, pi], pi being DND's `pi` (the double nearest to π): x - 2 pi k for
// the whole k that puts it there. IEEE remainder computes x - 2 pi k exactly, with k the nearest
// whole number to x / (2 pi), ties to even, so the result lies in [-pi, pi] for any finite x,
// however large (no loop, no rounding in the subtraction); -pi, reached only at a tie, becomes
// pi. So wrap(pi) = wrap(-pi) = wrap(3 pi) = pi exactly, and tiny angles come back unchanged.
// A period of twice the double pi differs from 2π by 2.4e-16, so the result differs from the
// reduction by the true 2π by k 2.4e-16 (about |x| 4e-17): within an ulp of x, no more than the
// uncertainty x carries anyway. NaN and ±inf give NaN.
inline double wrap(double x) {
  const double r = std::remainder(x, 2.0 * std::numbers::pi);
  return r == -std::numbers::pi ? std::numbers::pi : r;
}

// Radians to degrees and back: one product each, so deg(pi) = 180 and rad(90) = pi / 2 exactly.
inline double deg(double x) {
  return x * (180.0 / std::numbers::pi);
}

inline double rad(double x) {
  return x * (std::numbers::pi / 180.0);
}

// A comparison that is a zero crossing (runtime/network.hpp): `forced` is 0, and the value is the
// comparison's, except at an event the solver located on it, where it is +1 (true) or -1 (false),
// the comparison's value just past the crossing.
inline bool crossing(int forced, bool value) {
  return forced == 0 ? value : forced > 0;
}

// A floating base's initial coordinates (dynamics/joint.hpp: q = (p, w, x, y, z), v = [omega;
// v_origin] in body coordinates) from the plant settings: position, Z-Y-X Euler angles (rad) and
// a world-frame linear velocity, at zero angular velocity.
inline void floating_base_state(double x, double y, double z, double roll, double pitch, double yaw,
                                double vx, double vy, double vz, double* q, double* v) {
  const double cr = std::cos(0.5 * roll), sr = std::sin(0.5 * roll);
  const double cp = std::cos(0.5 * pitch), sp = std::sin(0.5 * pitch);
  const double cy = std::cos(0.5 * yaw), sy = std::sin(0.5 * yaw);
  q[0] = x;
  q[1] = y;
  q[2] = z;
  q[3] = cr * cp * cy + sr * sp * sy;  // Q = Qz(yaw) Qy(pitch) Qx(roll)
  q[4] = sr * cp * cy - cr * sp * sy;
  q[5] = cr * sp * cy + sr * cp * sy;
  q[6] = cr * cp * sy - sr * sp * cy;
  // v_origin = R^T v_world, R = Rz(yaw) Ry(pitch) Rx(roll).
  const double cR = std::cos(roll), sR = std::sin(roll), cP = std::cos(pitch), sP = std::sin(pitch),
               cY = std::cos(yaw), sY = std::sin(yaw);
  const double r[3][3] = {{cY * cP, cY * sP * sR - sY * cR, cY * sP * cR + sY * sR},
                          {sY * cP, sY * sP * sR + cY * cR, sY * sP * cR - cY * sR},
                          {-sP, cP * sR, cP * cR}};
  for (int i = 0; i < 3; ++i) {
    v[i] = 0.0;
    v[3 + i] = r[0][i] * vx + r[1][i] * vy + r[2][i] * vz;
  }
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
