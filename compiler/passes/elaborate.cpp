#include "compiler/passes/elaborate.hpp"

#include <memory>

namespace dyson::compiler::passes {

namespace {

using ir::RefKind;

// One module instance in the expansion: where its names went in the flat network.
struct Frame {
  const ir::Module* module = nullptr;
  const ir::Instance* instance = nullptr;  // in the parent; null for the system
  const Frame* parent = nullptr;
  std::string prefix;  // "" for the system, "hold." for its instance hold
  std::vector<int> parameters, signals, states, discrete_states;
  int first_fox = 0;  // the module's FOX units are network.foxes[first_fox...]
  // The sample rate its discrete blocks step at: the module's own, else its parent's; null and
  // 0: every step boundary.
  ir::ExprPtr tick;
  double period = 0;
  std::vector<std::unique_ptr<Frame>> children;  // per instance of the module
};

class Elaboration {
 public:
  Elaboration(ir::Network& network, Diagnostics& diagnostics)
      : network_(network), diagnostics_(diagnostics) {}

  // Lays out the flat network's blocks for `frame`, `depth` instances below the system, and
  // for the instances within it.
  bool allocate(Frame& frame, int depth = 0) {
    const ir::Module& m = *frame.module;
    blocks_ += m.parameters.size() + m.signals.size() + m.states.size() + m.machines.size() +
               m.foxes.size() + m.discrete_states.size() + m.instances.size();
    if (blocks_ > kNetworkBlockLimit) return size_limit_error(frame);
    for (const auto& p : m.parameters) {
      frame.parameters.push_back(static_cast<int>(network_.parameters.size()));
      network_.parameters.push_back({frame.prefix + p.name, p.type, nullptr, p.location});
    }
    for (const auto& s : m.signals) {
      frame.signals.push_back(static_cast<int>(network_.signals.size()));
      network_.signals.push_back(
          {frame.prefix + s.name, s.type, nullptr, s.location, m.name, frame.prefix});
    }
    for (const auto& s : m.states) {
      frame.states.push_back(static_cast<int>(network_.states.size()));
      network_.states.push_back(
          {frame.prefix + s.name, nullptr, nullptr, nullptr, nullptr, s.location});
    }
    for (const auto& machine : m.machines) network_.machines.push_back({machine, frame.prefix});
    frame.first_fox = static_cast<int>(network_.foxes.size());
    for (const auto& f : m.foxes) {
      ir::FlatFox flat;
      flat.name = frame.prefix + f.name;
      flat.location = f.location;
      network_.foxes.push_back(std::move(flat));
    }
    for (const auto& d : m.discrete_states) {
      frame.discrete_states.push_back(static_cast<int>(network_.discrete_states.size()));
      network_.discrete_states.push_back({frame.prefix + d.name, d.type, nullptr, nullptr, nullptr,
                                          d.location, d.fox < 0 ? -1 : frame.first_fox + d.fox});
    }
    // A sample rate applies to the module's discrete blocks and to those of the instances
    // inside it that have no rate of their own.
    if (m.rate_period > 0) {
      frame.period = m.rate_period;
      frame.tick = add_clock(frame.prefix, m, m.rate_period);
    } else if (frame.parent) {
      frame.period = frame.parent->period;
      frame.tick = frame.parent->tick;
    }
    for (const auto& inst : m.instances) {
      if (depth >= kInstanceDepthLimit) {
        diagnostics_.error(inst.location,
                           "instances nested more than " + std::to_string(kInstanceDepthLimit) +
                               " deep (docs/language.md, Limits): instance '" + inst.name +
                               "' of module " + inst.module->name + " is one level too many");
        return false;
      }
      for (const Frame* f = &frame; f; f = f->parent) {
        if (f->module == inst.module) {
          diagnostics_.error(inst.location, "module " + inst.module->name +
                                                " contains itself through instance '" +
                                                frame.prefix + inst.name + "'");
          return false;
        }
      }
      auto child = std::make_unique<Frame>();
      child->module = inst.module;
      child->instance = &inst;
      child->parent = &frame;
      child->prefix = frame.prefix + inst.name + ".";
      frame.children.push_back(std::move(child));
      if (!allocate(*frame.children.back(), depth + 1)) return false;
    }
    return true;
  }

  // Moves `frame`'s definitions into the flat network, and those of the instances within it.
  bool fill(const Frame& frame) {
    const ir::Module& m = *frame.module;
    for (std::size_t i = 0; i < m.parameters.size(); ++i) {
      auto& flat = network_.parameters[static_cast<std::size_t>(frame.parameters[i])];
      if (frame.instance && frame.instance->parameters[i]) {
        flat.default_value = rewrite(frame.instance->parameters[i], *frame.parent);
        flat.location = frame.instance->parameters[i]->location;
      } else if (m.parameters[i].default_value) {
        flat.default_value = rewrite(m.parameters[i].default_value, frame);
      }
    }
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      auto& flat = network_.signals[static_cast<std::size_t>(frame.signals[i])];
      const auto& s = m.signals[i];
      if (s.kind == ir::SignalKind::input) {
        if (!frame.instance) {
          diagnostics_.error(s.location, "system " + m.name +
                                             " cannot have inputs: its signals "
                                             "come from its plant and parameters");
          continue;
        }
        const auto& connection = frame.instance->inputs[i];
        flat.definition = rewrite(connection, *frame.parent);
        flat.location = connection->location;
      } else if (s.definition) {
        flat.definition = rewrite(s.definition, frame);
        flat.location = s.definition_location;
      }
    }
    for (std::size_t i = 0; i < m.states.size(); ++i) {
      auto& flat = network_.states[static_cast<std::size_t>(frame.states[i])];
      flat.initial = rewrite(m.states[i].initial, frame);
      flat.derivative = rewrite(m.states[i].derivative, frame);
      if (m.states[i].lower) flat.lower = rewrite(m.states[i].lower, frame);
      if (m.states[i].upper) flat.upper = rewrite(m.states[i].upper, frame);
      if (m.states[i].reset) {
        flat.reset = rewrite(m.states[i].reset, frame);
        flat.reset_to = rewrite(m.states[i].reset_to, frame);
        // Under a sample rate the reset, like every discrete block, happens at ticks only.
        if (frame.tick) {
          flat.reset =
              ir::binary(ir::Op::logical_and, frame.tick, flat.reset, m.states[i].location);
        }
      }
    }
    for (std::size_t i = 0; i < m.discrete_states.size(); ++i) {
      auto& flat = network_.discrete_states[static_cast<std::size_t>(frame.discrete_states[i])];
      const auto& d = m.discrete_states[i];
      flat.initial = rewrite(d.initial, frame);
      flat.next = rewrite(d.next, frame);
      if (d.when) flat.when = rewrite(d.when, frame);
      if (frame.tick) {
        flat.when = flat.when ? ir::binary(ir::Op::logical_and, frame.tick, flat.when, d.location)
                              : frame.tick;
      }
    }
    for (std::size_t i = 0; i < m.foxes.size(); ++i) {
      const auto& f = m.foxes[i];
      auto& flat = network_.foxes[static_cast<std::size_t>(frame.first_fox) + i];
      for (const auto& in : f.inputs) {
        flat.inputs.push_back({rewrite(in.value, frame), rewrite(in.min, frame),
                               rewrite(in.max, frame), rewrite(in.resolution, frame)});
      }
      for (const auto& [key, value] : f.settings)
        flat.settings.emplace_back(key, rewrite(value, frame));
      flat.error = rewrite(f.error, frame);
      flat.gate = rewrite(f.gate, frame);
      if (f.hold) flat.hold = rewrite(f.hold, frame);
      flat.output = frame.discrete_states[static_cast<std::size_t>(f.output)];
      flat.tick = frame.tick;
      flat.period = frame.period;
    }
    if (terms_ > kNetworkTermLimit) return size_limit_error(frame);
    for (const auto& child : frame.children) {
      if (!fill(*child)) return false;
    }
    return true;
  }

  // Moves a module-level expression into the flat network, as seen from `frame`.
  ir::ExprPtr rewrite(const ir::ExprPtr& e, const Frame& frame) {
    if (!e) return e;
    // Counted before the copy, which is as big, so that the limit stops it in time.
    terms_ += ir::node_count(*e);
    if (terms_ > kNetworkTermLimit) return e;
    return ir::substitute(e, [&](const ir::Ref& r, const ir::Expr& node) -> ir::ExprPtr {
      ir::Ref flat = r;
      switch (r.kind) {
        case RefKind::parameter:
          flat.index = frame.parameters[static_cast<std::size_t>(r.index)];
          break;
        case RefKind::signal: flat.index = frame.signals[static_cast<std::size_t>(r.index)]; break;
        case RefKind::state: flat.index = frame.states[static_cast<std::size_t>(r.index)]; break;
        case RefKind::discrete:
          flat.index = frame.discrete_states[static_cast<std::size_t>(r.index)];
          break;
        case RefKind::instance_output:
          flat.kind = RefKind::signal;
          flat.index = frame.children[static_cast<std::size_t>(r.index)]
                           ->signals[static_cast<std::size_t>(r.port)];
          flat.port = 0;
          break;
        case RefKind::started:
          // An edge under a sample rate fires only at a tick, once per crossing.
          if (r.port == ir::kEdgeClock && frame.tick) {
            return ir::binary(ir::Op::logical_and, std::make_shared<ir::Expr>(node), frame.tick,
                              node.location);
          }
          return std::make_shared<ir::Expr>(node);
        case RefKind::sensor:
        case RefKind::time: return std::make_shared<ir::Expr>(node);
      }
      return ir::reference(flat, node.type, node.location);
    });
  }

 private:
  bool size_limit_error(const Frame& frame) {
    const SourceLocation where = frame.instance ? frame.instance->location : frame.module->location;
    const bool blocks = blocks_ > kNetworkBlockLimit;
    diagnostics_.error(
        where, "the system's flat network grows past " +
                   std::to_string((blocks ? kNetworkBlockLimit : kNetworkTermLimit) / 1'000'000) +
                   (blocks ? " million blocks" : " million expression terms") +
                   " here (docs/language.md, Limits): each instance copies its "
                   "module's blocks and expressions; instantiate fewer or smaller "
                   "modules");
    return false;
  }

  // A module's clock: `rate.due`, the time of its next tick, and `rate.tick`, true at the first
  // step boundary at or after each multiple of the period (with half a nanosecond of slack, as
  // `after`, so that a period of ten steps is exactly ten steps).
  ir::ExprPtr add_clock(const std::string& prefix, const ir::Module& m, double period) {
    const SourceLocation where = m.location;
    auto number = [&](double v) { return ir::constant(v, ir::Type::real, where); };
    const auto now =
        ir::binary(ir::Op::add, ir::reference({RefKind::time, 0, 0}, ir::Type::real, where),
                   number(5e-10), where);
    const int due = static_cast<int>(network_.discrete_states.size());
    const auto due_ref = ir::reference({RefKind::discrete, due, 0}, ir::Type::real, where);
    const int tick = static_cast<int>(network_.signals.size());
    network_.signals.push_back({prefix + "rate.tick", ir::Type::boolean,
                                ir::binary(ir::Op::greater_equal, now, due_ref, where), where,
                                m.name, prefix, true});
    const auto tick_ref = ir::reference({RefKind::signal, tick, 0}, ir::Type::boolean, where);
    const auto next = ir::binary(
        ir::Op::multiply,
        ir::binary(ir::Op::add,
                   ir::call(ir::Function::floor,
                            {ir::binary(ir::Op::divide, now, number(period), where)}, where),
                   number(1), where),
        number(period), where);
    network_.discrete_states.push_back(
        {prefix + "rate.due", ir::Type::real, number(0), next, tick_ref, where, -1});
    return tick_ref;
  }

  ir::Network& network_;
  Diagnostics& diagnostics_;
  std::size_t blocks_ = 0;  // so far, against kNetworkBlockLimit
  std::size_t terms_ = 0;   // so far, against kNetworkTermLimit
};

}  // namespace

ir::Network elaborate(const ir::Module& system, Diagnostics& diagnostics) {
  ir::Network network;
  network.name = system.name;
  network.location = system.location;
  Elaboration elaboration(network, diagnostics);
  Frame top;
  top.module = &system;
  if (!elaboration.allocate(top) || !elaboration.fill(top)) return network;
  // derivatives() sees only fields and update() fields and time, not the plant's sensors or
  // the state vector: an expression there that reads more gets a signal of its own, computed in
  // evaluate().
  auto hoist = [&](ir::ExprPtr& e, const std::string& name, bool time_is_input) {
    if (!e) return;
    bool reads_inputs = false;
    ir::for_each_ref(*e, [&](const ir::Ref& r) {
      reads_inputs |= r.kind == ir::RefKind::sensor || r.kind == ir::RefKind::state ||
                      (time_is_input && r.kind == ir::RefKind::time);
    });
    if (!reads_inputs) return;
    const int index = static_cast<int>(network.signals.size());
    network.signals.push_back({name, e->type, e, e->location, system.name, ""});
    e = ir::reference({ir::RefKind::signal, index, 0}, e->type, e->location);
  };
  for (auto& state : network.states) {
    hoist(state.derivative, state.name + ".rate", true);
    hoist(state.reset, state.name + ".reset", false);
    hoist(state.reset_to, state.name + ".to", false);
  }
  for (auto& d : network.discrete_states) {
    hoist(d.next, d.name + ".next", false);
    hoist(d.when, d.name + ".when", false);
  }
  for (auto& f : network.foxes) {
    for (std::size_t i = 0; i < f.inputs.size(); ++i) {
      hoist(f.inputs[i].value, f.name + ".input" + std::to_string(i + 1), false);
    }
    hoist(f.error, f.name + ".error", false);
    hoist(f.gate, f.name + ".gate", false);
    hoist(f.hold, f.name + ".hold", false);
  }
  if (system.plant) {
    // Initial joint states are parameters too, so `--set arm.hinge.q0=0.3` works.
    const ir::Plant& plant = *system.plant;
    network.plant = &plant;
    for (const auto& joint : plant.joints) {
      const std::string base = plant.name + "." + joint.name + ".";
      const auto settings = ir::initial_settings(joint.kind);
      std::vector<int>& slots = network.plant_initial.emplace_back();
      for (std::size_t k = 0; k < settings.size(); ++k) {
        const ir::ExprPtr& value = joint.initial[k];
        network.parameters.push_back({base + settings[k], ir::Type::real,
                                      value ? elaboration.rewrite(value, top)
                                            : ir::constant(0.0, ir::Type::real, plant.location),
                                      value ? value->location : plant.location});
        slots.push_back(static_cast<int>(network.parameters.size()) - 1);
      }
    }
    for (const auto& a : system.actuators) {
      network.actuators.push_back(
          {a.coordinate, a.name, elaboration.rewrite(a.value, top), a.location});
    }
  }
  return network;
}

}  // namespace dyson::compiler::passes
