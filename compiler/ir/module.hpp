// The IR of DND modules and systems, after name resolution and type checking: every name is an
// index, every expression typed. Built by passes/lower; read by passes/elaborate.
#pragma once

#include "compiler/ir/expr.hpp"
#include "compiler/ir/name_index.hpp"

#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace dyson::compiler::ir {

struct Parameter {
  std::string name;
  Type type = Type::real;
  ExprPtr default_value;  // may refer to earlier parameters; null: must be given per instance
  SourceLocation location;
};

enum class SignalKind { input, output, local };

struct Signal {
  std::string name;
  SignalKind kind = SignalKind::local;
  Type type = Type::real;
  ExprPtr definition;                  // null for inputs
  SourceLocation location;             // the declaration
  SourceLocation definition_location;  // the equation that defines it
};

// A continuous state: one `integrate(...)` block.
struct State {
  std::string name;
  ExprPtr derivative;
  ExprPtr initial;       // parameters and constants only
  ExprPtr lower, upper;  // optional limits (constants): the state is held inside them
  SourceLocation location;
  // Optional, together: at a step boundary (or located event) where `reset` holds, the state
  // becomes `reset_to` (over signals, time and discrete states), with the discrete blocks.
  ExprPtr reset = nullptr, reset_to = nullptr;
};

// The state of a discrete block (pre, an edge's memory, hold, a timer's last event, a state
// machine's state): at every step boundary, `if (when) value = next;`, all blocks at once.
struct DiscreteState {
  std::string name;
  Type type = Type::real;
  ExprPtr initial;  // constant
  ExprPtr next;     // over signals, time and discrete states
  ExprPtr when;     // bool; null: at every step boundary
  SourceLocation location;
  int fox = -1;  // >= 0: the output of that FOX unit (`next` is its recall, see FoxBlock)
};

// A FOX learning unit (runtime/fox/unit.hpp, docs/fox.md). At each step boundary its output is
// recalled at `inputs` (held while `hold` is false, when given), then it learns from `error`
// under `gate`. Settings are constants, by their DND names (runtime/fox/fox_settings.hpp's
// table): n_a, weights, t_max or tau, alpha1, alpha2, beta, min, max, seed, gate_error, gate_edge.
struct FoxBlock {
  std::string name;
  struct Input {
    ExprPtr value, min, max, resolution;
  };
  std::vector<Input> inputs;
  std::vector<std::pair<std::string, ExprPtr>> settings;
  ExprPtr error, gate, hold;  // hold may be null
  int output = -1;            // the discrete state that holds its output
  // Under a module sample rate (flat networks only): the unit recalls and learns only when
  // `tick` holds, and its control period is `period` (s); null and 0 otherwise.
  ExprPtr tick;
  double period = 0;
  SourceLocation location;
};

// A state machine as `dyson graph` draws it: its states and transitions, labelled with their
// guards as written (the logic itself is in the module's signals and discrete states).
struct MachineDiagram {
  std::string name;                 // "leg": its signals are "leg.state", "leg.gain", ...
  std::vector<std::string> states;  // in declaration order (the indices of `leg.state`)
  int initial = 0;
  struct Transition {
    int from = 0, to = 0;
    std::string label;  // "when touchdown", "after 0.3 s"
  };
  std::vector<Transition> transitions;  // per state, in the order they are tried
  std::string parent;                   // nested: the machine and the state it lives in
  int parent_state = -1;
};

// A vector signal `v: real[N]`, scalarised by passes/lower into the N consecutive signals
// `v[0]` ... `v[N-1]` from `first`: the record lets expressions and other modules' instances
// resolve the vector by its name.
struct VectorSignal {
  std::string name;
  int first = 0;
  int size = 0;
  SignalKind kind = SignalKind::local;
};

struct Module;

struct Instance {
  std::string name;
  const Module* module = nullptr;
  std::vector<ExprPtr> parameters;  // per module parameter; null: the module's default
  std::vector<ExprPtr> inputs;      // per module signal; set for its inputs only
  SourceLocation location;
};

enum class JointKind { revolute, prismatic, spherical, floating };

// The initial-state settings a joint of this kind takes in the plant block (`hinge.q0 = 0.3;`),
// each also a run parameter (`--set arm.hinge.q0=0.3`): revolute and prismatic q0, v0; floating
// x0 y0 z0 (m), roll0 pitch0 yaw0 (Z-Y-X Euler, rad), vx0 vy0 vz0 (world, m/s); spherical none
// (it starts at the identity, at rest).
std::span<const char* const> initial_settings(JointKind kind);

// A robot model bound to the system, loaded and checked at compile time.
struct Plant {
  std::string name;
  std::string model_display_path;    // as the user's file names it, resolved for messages
  std::string model_text;            // the URDF, embedded in the generated code
  std::string terrain_display_path;  // empty: table 7.1's flat ground
  std::string terrain_text;          // the terrain JSON, embedded too
  int num_positions = 0;
  int num_velocities = 0;
  struct Joint {
    std::string name;
    JointKind kind = JointKind::revolute;
    int q_index = 0;
    int v_index = 0;
    std::vector<ExprPtr> initial;  // per initial_settings(kind); null: 0
  };
  std::vector<Joint> joints;  // every movable joint, in model order
  // A measured sensor the network reads (runtime/plant/plant_measurement.hpp), in first-use order;
  // a sensor Ref with SensorQuantity::measured indexes this.
  struct Measurement {
    std::string target;    // link, contact point or ball joint
    std::string quantity;  // "vx", "contact", "angle_x"
    Type type = Type::real;
  };
  std::vector<Measurement> measurements;
  SourceLocation location;
};

// `plant.joint.torque = value;` (or `.force`, `.torque_x`): one velocity coordinate's effort.
struct Actuator {
  int coordinate = 0;  // velocity index
  std::string name;    // "hinge.torque", for code comments and the graph
  ExprPtr value;
  SourceLocation location;
};

struct Module {
  std::string name;
  bool is_system = false;
  SourceLocation location;
  double rate_period = 0;  // s; > 0: `rate`, its discrete blocks step at that period
  std::vector<Parameter> parameters;
  std::vector<Signal> signals;
  std::vector<VectorSignal> vectors;
  std::vector<State> states;
  std::vector<DiscreteState> discrete_states;
  std::vector<FoxBlock> foxes;
  std::vector<Instance> instances;
  std::unique_ptr<Plant> plant;  // systems only
  std::vector<Actuator> actuators;
  std::vector<MachineDiagram> machines;

  int find_signal(std::string_view n) const;
  int find_parameter(std::string_view n) const;
  const VectorSignal* find_vector(std::string_view n) const;
  const VectorSignal* vector_of(int signal) const;  // the vector a signal is an element of
  std::vector<int> inputs() const;                  // signal indices, in declaration order

 private:
  NameIndex signal_index_, parameter_index_, vector_index_;
};

// A file-level `const`: a named constant expression (of constants), visible in every module.
struct Constant {
  std::string name;
  ExprPtr value;
  SourceLocation location;
};

struct Program {
  std::vector<std::unique_ptr<Module>> modules;  // in source order
  std::vector<Constant> constants;
  const Module* find(std::string_view name) const;
  const Constant* find_constant(std::string_view name) const;

 private:
  NameIndex module_index_, constant_index_;
};

}  // namespace dyson::compiler::ir
