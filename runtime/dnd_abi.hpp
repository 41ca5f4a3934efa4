// The runtime's DND functions (runtime/dnd_math.hpp) under C names, for code that the JIT
// (compiler/jit/) compiles in process: it calls these where the generated C++ calls
// dyson::runtime::sgn and the others, so both paths compute the same bits. dnd_abi.cpp is not
// part of the runtime library: clang compiles it to LLVM bitcode when Dyson is built, and the
// JIT links the definitions into its modules and inlines them (compiler/jit/runtime_bitcode.hpp),
// as g++ inlines dnd_math.hpp into the generated C++.
#pragma once

extern "C" {
double dyson_sgn(double x);
double dyson_sign(double x);
double dyson_clamp(double x, double lo, double hi);
double dyson_wrap(double x);
double dyson_deg(double x);
double dyson_rad(double x);
}
