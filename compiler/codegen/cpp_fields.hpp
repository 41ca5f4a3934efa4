// The fields of a generated network: its parameters, signals and discrete states, declared in
// plain structs that the generated class derives from, at most kFieldsPerStruct each, and zeroed
// by value-initialising those bases in the constructor. Why not members of the class itself:
// g++ parses a class's members in quadratic time (26,000 fields: 3.3 s), and a default member
// initialiser per field makes the constructor one function of 26,000 stores (10 s at -O2).
// Derived, the fields keep their plain names in the class's member functions, and `&Class::f`
// still converts to a `T Class::*` for the signal table.
#pragma once

#include "compiler/codegen/cpp_names.hpp"
#include "compiler/ir/network.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace dyson::compiler::codegen {

inline constexpr std::size_t kFieldsPerStruct = 1024;

// The C++ type of a DND value. An int is held in a double (exact to 2^53), so traces and
// parameters treat it as a number.
std::string cpp_type(ir::Type t);

// The structs' names: "<Class>Fields_", or "<Class>Fields0_", "<Class>Fields1_", ... when there
// are several. They end in '_', which no DND name does. None for a network without fields.
std::vector<std::string> field_struct_names(const ir::Network& network,
                                            const std::string& class_name);

// The structs' definitions, each field with its `// file.dnd:LINE` comment.
// Precondition: `struct_names` is field_struct_names(network, ...).
std::string field_structs(const ir::Network& network, const CppNames& names,
                          const std::vector<std::string>& struct_names);

}  // namespace dyson::compiler::codegen
