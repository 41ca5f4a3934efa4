#include "runtime/dnd_abi.hpp"

#include "runtime/dnd_math.hpp"

extern "C" {
double dyson_sgn(double x) {
  return dyson::runtime::sgn(x);
}
double dyson_sign(double x) {
  return dyson::runtime::sign(x);
}
double dyson_clamp(double x, double lo, double hi) {
  return dyson::runtime::clamp(x, lo, hi);
}
double dyson_wrap(double x) {
  return dyson::runtime::wrap(x);
}
double dyson_deg(double x) {
  return dyson::runtime::deg(x);
}
double dyson_rad(double x) {
  return dyson::runtime::rad(x);
}
void dyson_floating_base_state(double x, double y, double z, double roll, double pitch, double yaw,
                               double vx, double vy, double vz, double* q, double* v) {
  dyson::runtime::floating_base_state(x, y, z, roll, pitch, yaw, vx, vy, vz, q, v);
}
}
