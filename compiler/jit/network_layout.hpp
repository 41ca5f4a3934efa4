// Internal to compiler/jit/: where a JIT-compiled network keeps its values. The generated C++
// holds parameters, signals and discrete states as fields of a class; the JIT's kernels read and
// write the same values in two flat arrays the JitNetwork owns, one of doubles (real and int
// values) and one of bools (one byte each, 0 or 1, as C++ stores a bool), at slots fixed here.
// The update's scratch (next_, reset_, reset_to_ of the generated class) and the FOX units'
// input arrays live there too, so that a kernel split into parts passes only the arrays.
#pragma once

#include "compiler/ir/network.hpp"

#include <vector>

namespace dyson::compiler::jit {

struct Slot {
  bool boolean = false;  // in the bool array, else in the double array
  int index = 0;
};

struct NetworkLayout {
  explicit NetworkLayout(const ir::Network& network);

  std::vector<Slot> parameters, signals, discrete;
  std::vector<int> next;          // per discrete state: its next value (a double)
  std::vector<int> reset_states;  // the states with a reset, in order
  std::vector<int> reset_flag;    // per reset_states entry: bool slot of reset_[j]
  std::vector<int> reset_to;      // per reset_states entry: double slot of reset_to_[j]
  std::vector<int> fox_inputs;    // per FOX unit: the double slot of its first input
  int started = 0, changed = 0, periodic = 0;  // bool slots
  int num_reals = 0, num_bools = 0;
};

}  // namespace dyson::compiler::jit
