// Code generation: one C++ class per DND system, implementing runtime::Network (see
// runtime/network.hpp): parameters and signals as fields named after the DND source, each
// assignment with a `// file.dnd:LINE` comment, evaluation in the scheduled order.
#pragma once

#include "compiler/ir/network.hpp"

#include <string>

namespace dyson::compiler::codegen {

struct EmitOptions {
  std::string dyson_version;
};

// Precondition: `network` was elaborated and scheduled without errors.
std::string emit_cpp(const ir::Network& network, const EmitOptions& options);

}  // namespace dyson::compiler::codegen
