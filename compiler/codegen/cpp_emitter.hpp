// Code generation: one C++ class per DND system, implementing runtime::Network (see
// runtime/network.hpp): parameters and signals as fields named after the DND source, each
// assignment with a `// file.dnd:LINE` comment, evaluation in the scheduled order. A large
// network's functions are split into parts and its file into sections (cpp_sections.hpp).
#pragma once

#include "compiler/codegen/cpp_sections.hpp"
#include "compiler/ir/network.hpp"

#include <string>

namespace dyson::compiler::codegen {

struct EmitOptions {
  std::string dyson_version;
  // How much code a section holds (cpp_sections.hpp); tests lower it to section small networks.
  double section_cost = kSectionCost;
};

// Precondition: `network` was elaborated and scheduled without errors.
std::string emit_cpp(const ir::Network& network, const EmitOptions& options);

}  // namespace dyson::compiler::codegen
