// The block diagram of a flat network in Graphviz's DOT language (`dyson graph`): one node per
// signal, labelled with its DND definition; one cluster per module instance, nested as the
// instances are; the plant, with its sensors and actuators; integrators and discrete blocks
// with their inputs drawn dashed.
#pragma once

#include "compiler/ir/network.hpp"

#include <string>

namespace dyson::compiler::codegen {

std::string emit_dot(const ir::Network& network);

}  // namespace dyson::compiler::codegen
