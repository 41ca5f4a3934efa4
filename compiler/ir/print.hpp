// IR expressions printed back in DND syntax, with flat names: for block-diagram labels, pass
// dumps and messages.
#pragma once

#include "compiler/ir/network.hpp"

#include <string>

namespace dyson::compiler::ir {

// `network` names the references (signals, parameters, states, discrete states, plant sensors).
std::string to_dnd(const Expr& e, const Network& network);

}  // namespace dyson::compiler::ir
