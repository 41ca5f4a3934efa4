// Internal to compiler/jit/: the runtime's math (runtime/dnd_abi.cpp, the C names of
// runtime/dnd_math.hpp's functions) as LLVM bitcode, compiled by clang 14 when Dyson is built
// and embedded in dyson_jit, as Halide embeds its runtime (docs/STYLE.md): the JIT links the
// functions a module calls into that module, where they inline into the kernels as g++ inlines
// dnd_math.hpp into the generated C++. So their bodies are written once, in dnd_math.hpp.
#pragma once

#include <llvm/IR/Module.h>
#include <llvm/Support/Error.h>

#include <string>
#include <string_view>

namespace dyson::compiler::jit {

// The bitcode's bytes.
std::string_view runtime_bitcode();

// A hash of the bitcode, part of the object cache's key: a changed runtime is compiled anew.
const std::string& runtime_bitcode_hash();

// Links into `module` the definitions of the runtime's functions that it declares (dyson_sgn,
// dyson_wrap, ...), if any: internal to the module (each module has its own copy), always
// inlined (also by the quick compile's pipeline), compiled for the module's target. Precondition:
// the module's target triple and data layout are set. An error if the bitcode cannot be read
// or linked (a bug in Dyson's build).
llvm::Error link_runtime(llvm::Module& module);

}  // namespace dyson::compiler::jit
