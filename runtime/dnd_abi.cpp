// Compiled to LLVM bitcode for the JIT (compiler/CMakeLists.txt), with clang 14, not by the
// build's compiler: only <cmath> and dnd_math.hpp's inline functions, so that what the JIT
// inlines is exactly dnd_math.hpp's code.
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
}
