// The runtime's DND functions (runtime/dnd_math.hpp) under C names, for code that the JIT
// (compiler/jit/) compiles in process: it calls these where the generated C++ calls
// dyson::runtime::sgn and the others, so both paths compute the same bits.
#pragma once

extern "C" {
double dyson_sgn(double x);
double dyson_sign(double x);
double dyson_clamp(double x, double lo, double hi);
double dyson_wrap(double x);
double dyson_deg(double x);
double dyson_rad(double x);
void dyson_floating_base_state(double x, double y, double z, double roll, double pitch, double yaw,
                               double vx, double vy, double vz, double* q, double* v);
}
