// The seam between generated code and the runtime kernel.
//
// `dyson emit` writes one C++ class per DND system that implements `Network`; the runtime (the
// simulator loop, the trace writer, parameter overrides) drives it only through this interface.
// This header is the only Dyson header generated code includes, so it stays light: no Eigen, no
// containers, no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "runtime/learner.hpp"
#include "runtime/plant/plant_measurement.hpp"

namespace dyson::runtime {

enum class SignalType : std::uint8_t { real, boolean };

// A named signal of the network, readable after `evaluate()`: what the trace can log.
struct SignalInfo {
  const char* name;      // qualified DND name: "theta", "hold.force" (instance.signal)
  SignalType type;       // real -> `const double*`, boolean -> `const bool*`
  const void* value;     // address of the field that holds the value
  const char* location;  // "file.dnd:LINE" where the signal is defined
};

// Supplies parameter values: a command-line override, or the DND default given here.
// Called only from `bind_parameters()`, never on the per-step path.
class ParameterSource {
 public:
  virtual ~ParameterSource() = default;
  virtual double real(std::string_view qualified_name, double default_value) = 0;
};

// What the network's `plant` declaration asks the runtime to simulate. The URDF and terrain texts
// are embedded in the generated code, so a simulator does not depend on files that may move.
struct PlantDescription {
  const char* name;            // the DND name of the plant
  const char* urdf_path;       // where the compiler read the model, for messages
  const char* urdf_text;       // the model itself
  std::size_t num_positions;   // nq the compiler saw; checked again when the runtime loads it
  std::size_t num_velocities;  // nv
  // The measured sensors the network reads, in the order of PlantIO::measurements.
  const plant::MeasurementRequest* measurements = nullptr;
  std::size_t num_measurements = 0;
  // The world: a terrain JSON file (dynamics/terrain.hpp); null: table 7.1's flat ground.
  const char* terrain_path = nullptr;
  const char* terrain_text = nullptr;
};

// The plant's side of one evaluation: sensors in, actuators out, all in model joint order.
struct PlantIO {
  const double* q = nullptr;  // joint positions (nq)
  const double* v = nullptr;  // joint velocities (nv)
  double* tau = nullptr;      // joint efforts (nv); zeroed by the runtime before `evaluate()`
  // The values of PlantDescription::measurements at (q, v), computed by the runtime before
  // `evaluate()`; booleans are 0 or 1.
  const double* measurements = nullptr;
};

// A compiled DND system. It is constructed once; `bind_parameters()` fixes its parameters before a
// run; then the runtime calls `evaluate()` and `derivatives()` at every integration stage.
// Continuous states live in the runtime's state vector, not in the network.
class Network {
 public:
  virtual ~Network() = default;

  virtual const char* name() const = 0;

  // Parameters of the system and of every instance inside it, by qualified name.
  virtual void bind_parameters(ParameterSource& source) = 0;

  // Continuous states: the integrators of the network.
  virtual std::size_t num_states() const = 0;
  virtual void initial_state(double* x) const = 0;
  // The DND name of each continuous state (the integrator's signal), for messages.
  virtual std::span<const char* const> state_names() const = 0;

  // The plant, or nullptr for a network without one.
  virtual const PlantDescription* plant() const = 0;
  // The plant's initial joint positions and velocities (parameters `plant.joint.q0` / `.v0`).
  virtual void initial_plant_state(double* q, double* v) const = 0;

  // Computes every signal at time t from the continuous states x and the plant sensors, and writes
  // the actuator efforts into io.tau. Allocates nothing.
  virtual void evaluate(double t, const double* x, PlantIO& io) = 0;
  // dx/dt of the continuous states, from the signals of the last `evaluate()`.
  virtual void derivatives(double* dxdt) const = 0;

  // Discrete time. Discrete blocks (pre, edges, hold, timers, state machines) keep their state in
  // the network; their outputs hold still during a step (zero-order hold). `reset()` sets that
  // state to its initial values (after `bind_parameters()`). At every step boundary, after
  // `evaluate()` there, `update(t, x)` advances the discrete state from the signals just computed,
  // and may set continuous states (integrator limits and resets). It returns true when anything
  // the continuous part reads changed (the derivatives, the actuators, the zero crossings, a
  // state), so the caller must evaluate again before integrating; signals that only the discrete
  // blocks and the trace read may be stale until the next `evaluate()`.
  virtual void reset() {}
  // The period at which `update()` will be called (the step, or the control period), set once
  // before the first `reset()`: learning blocks are built for it.
  virtual void set_control_period(double dt) { static_cast<void>(dt); }
  // `periodic` is true at the control period's boundaries and false at an event located
  // between them (a zero crossing found by CVODE): learning blocks train only on periodic calls,
  // since their rates are per control period.
  virtual bool update(double t, double* x, bool periodic) {
    static_cast<void>(t);
    static_cast<void>(x);
    static_cast<void>(periodic);
    return false;
  }

  virtual std::span<const SignalInfo> signals() const = 0;

  // Events for a variable-step solver: functions of the last `evaluate()` (its time, states,
  // sensors and signals) whose sign changes mark a threshold crossing (an edge of `x > c`, a
  // machine guard: `lhs - rhs` of each comparison that feeds a discrete block); CVODE's root
  // finding locates them, and the runtime then calls `update()` at that instant.
  virtual std::size_t num_zero_crossings() const { return 0; }
  virtual void zero_crossings(double* g) const { static_cast<void>(g); }
  // At an event the solver located: per zero crossing, +1 if it rose through zero, -1 if it fell,
  // 0 if it did not cross. The solver stops at or just past a root, where a comparison may still
  // read its old value (at g == 0, `x > c` is false): until the next call, each comparison that
  // crossed evaluates as just past its crossing, in `evaluate()` and `update()` alike. nullptr:
  // no event, every comparison as computed. Allocates nothing.
  virtual void set_crossing_directions(const int* directions) { static_cast<void>(directions); }
  // Time events: zero crossings whose g moves only with time between step boundaries, at a
  // rate the discrete state gives (an `after` timer, `since(e) > c`, a `pulse`). Their instants,
  // t - g / rate, are known at a step's start, and a fixed-step solver ends its step there, so
  // timers are exact under every solver. `crossing_time_rates` writes d g/dt per zero crossing
  // (0: not a time event, or not now), valid from an update() to the next; allocates nothing.
  virtual std::size_t num_time_events() const { return 0; }
  virtual void crossing_time_rates(double* rates) const { static_cast<void>(rates); }

  // The network's learning blocks, for training runs and checkpoints. Generated FOX units are
  // built at the first reset(), so before it the entries may be null.
  virtual std::span<Learner* const> learners() { return {}; }
};

}  // namespace dyson::runtime

// Every generated simulator defines this factory; the runtime's `main` calls it.
std::unique_ptr<dyson::runtime::Network> dyson_make_network();
