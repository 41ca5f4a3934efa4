// The flat network of one system: every instance expanded, every name qualified
// ("hold.force"), in the order the generated code evaluates it. Built by passes/elaborate and
// passes/schedule; read by codegen.
#pragma once

#include "compiler/ir/expr.hpp"
#include "compiler/ir/module.hpp"

#include <string>
#include <vector>

namespace dyson::compiler::ir {

struct FlatParameter {
  std::string name;
  Type type = Type::real;
  ExprPtr default_value;  // refers only to earlier flat parameters
  SourceLocation location;
};

struct FlatSignal {
  std::string name;
  Type type = Type::real;
  ExprPtr definition;       // refers to flat signals, parameters, states, sensors, time
  SourceLocation location;  // the equation that defines it
  std::string module;       // the module it belongs to, for messages ("LLJC")
  std::string instance;     // the instance path it belongs to: "" (the system), "hold.", "a.b."
  // A module sample rate's `rate.tick`: it steps on the simulation grid, so it is no zero
  // crossing (passes/events).
  bool sample_clock = false;
};

struct FlatState {
  std::string name;
  ExprPtr initial;
  ExprPtr derivative;
  ExprPtr lower, upper;  // optional limits
  SourceLocation location;
  ExprPtr reset = nullptr, reset_to = nullptr;  // optional: State::reset, State::reset_to
};

struct FlatDiscreteState {
  std::string name;
  Type type = Type::real;
  ExprPtr initial, next, when;
  SourceLocation location;
  int fox = -1;  // >= 0: the output of that FOX unit
  // Whether the continuous part (the derivatives, the actuators, a zero crossing) reads it, so
  // that its change at a step boundary needs a fresh evaluation; set by passes/events.
  bool read_by_solver = true;
};

// A threshold crossing that drives a discrete block: a comparison `lhs OP rhs` of numbers whose
// operands vary between step boundaries. Its zero-crossing function is lhs - rhs (CVODE locates
// its roots); set by passes/events.
struct Crossing {
  ExprPtr comparison;  // a binary node with Op less, less_equal, greater or greater_equal
  // The same comparison elsewhere (an edge's condition is read by its signal and by its
  // memory's next value): one crossing, one root function.
  std::vector<ExprPtr> copies;
  std::string signal;  // where it appears first: the signal, state or discrete block
  // d(lhs - rhs)/dt between step boundaries when the comparison reads time (affinely) and
  // nothing that the solver integrates: a time event, whose instant the step's start gives
  // (`after d`, `since(e) > c`, `pulse`). An expression of values that hold still during a step
  // (passes/time_rate); nullptr: a state event, found only by root finding.
  ExprPtr time_rate;
};

// A FOX unit with flat names; its expressions read only fields (sensors are hoisted).
using FlatFox = FoxBlock;

using FlatActuator = Actuator;

// A machine's diagram in an instance: its signals are prefixed by `instance` ("hip." + "leg.").
struct FlatMachine {
  MachineDiagram diagram;
  std::string instance;  // "" (the system), "hold.", "a.b."
};

struct Network {
  std::string name;
  SourceLocation location;
  std::vector<FlatParameter> parameters;
  std::vector<FlatSignal> signals;
  std::vector<FlatState> states;
  std::vector<FlatDiscreteState> discrete_states;
  std::vector<FlatFox> foxes;
  const Plant* plant = nullptr;
  // Per plant joint, per initial_settings(kind): the flat parameter that holds it.
  std::vector<std::vector<int>> plant_initial;
  std::vector<FlatActuator> actuators;
  std::vector<FlatMachine> machines;  // for the graph only
  std::vector<int> evaluation_order;  // signal indices; set by passes/schedule
  std::vector<Crossing> crossings;    // set by passes/events
};

// Whether the network has a discrete part (discrete blocks, integrator resets or limits): what
// reset() and update() of the generated class (codegen/) and of the JIT's network (jit/) do.
inline bool has_discrete_time(const Network& network) {
  if (!network.discrete_states.empty()) return true;
  for (const auto& s : network.states) {
    if (s.reset || s.lower || s.upper) return true;
  }
  return false;
}

// A crossing's comparison holds just past a rising root (+1: > and >=) or a falling one (-1).
inline int rising_direction(const Crossing& crossing) {
  const Op op = crossing.comparison->op;
  return op == Op::greater || op == Op::greater_equal ? 1 : -1;
}

}  // namespace dyson::compiler::ir
