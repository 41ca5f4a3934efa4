#include "compiler/passes/lower_machine.hpp"

#include "runtime/name_suggestions.hpp"

namespace dyson::compiler::passes {

namespace {

using ir::ExprPtr;
using ir::Op;
using ir::RefKind;
using ir::Type;

constexpr double kAfterTolerance = 5e-10;  // s

int add_signal(ir::Module& m, std::string name, Type type, SourceLocation where) {
  ir::Signal s;
  s.name = std::move(name);
  s.kind = ir::SignalKind::local;
  s.type = type;
  s.location = s.definition_location = where;
  m.signals.push_back(std::move(s));
  return static_cast<int>(m.signals.size()) - 1;
}

ExprPtr signal_ref(const ir::Module& m, int index, SourceLocation where) {
  return ir::reference({RefKind::signal, index, 0}, m.signals[static_cast<std::size_t>(index)].type,
                       where);
}

int find_state(const ast::Machine& syntax, const std::string& name) {
  for (std::size_t i = 0; i < syntax.states.size(); ++i) {
    if (syntax.states[i].name.name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string_view> state_names(const ast::Machine& syntax) {
  std::vector<std::string_view> names;
  for (const auto& s : syntax.states) names.push_back(s.name.name);
  return names;
}

}  // namespace

void declare_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                     Scope& scope, Diagnostics& diagnostics) {
  const std::string& name = syntax.name.name;
  const SourceLocation where = located(file, syntax.name);
  scope.member_blocks.insert(name);
  std::set<std::string> members{"state", "time_in_state", "next"};
  for (const auto& out : syntax.outputs) {
    if (out.kind != "output") {
      diagnostics.error(located(file, out),
                        "a machine declares only outputs ('output " + out.name.name + ": real;')");
      continue;
    }
    if (!out.type) {
      diagnostics.error(located(file, out.name), "machine output '" + out.name.name +
                                                     "' needs a type, e.g. 'output " +
                                                     out.name.name + ": real;'");
      continue;
    }
    auto type = parse_type(file, *out.type, diagnostics);
    if (!type) continue;
    if (!members.insert(out.name.name).second) {
      diagnostics.error(located(file, out.name),
                        "machine " + name + " already has a member '" + out.name.name + "'");
      continue;
    }
    add_signal(module, name + "." + out.name.name, *type, located(file, out.name));
  }
  for (const auto& state : syntax.states) {
    if (!members.insert(state.name.name).second) {
      diagnostics.error(
          located(file, state.name),
          "machine " + name + " already has a state or output named '" + state.name.name + "'");
      continue;
    }
    add_signal(module, name + "." + state.name.name, Type::boolean, located(file, state.name));
  }
  add_signal(module, name + ".state", Type::real, where);
  add_signal(module, name + ".time_in_state", Type::real, where);
  add_signal(module, name + ".next", Type::real, where);
}

void define_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                    Scope& scope, Diagnostics& diagnostics) {
  const std::string& name = syntax.name.name;
  const SourceLocation where = located(file, syntax.name);
  const int initial = find_state(syntax, syntax.initial.name);
  if (initial < 0) {
    diagnostics.error(located(file, syntax.initial),
                      "machine " + name + " has no state '" + syntax.initial.name + "'" +
                          runtime::did_you_mean(syntax.initial.name, state_names(syntax)));
    return;
  }
  auto member = [&](const std::string& n) { return module.find_signal(name + "." + n); };
  const auto time = ir::reference({RefKind::time, 0, 0}, Type::real, where);
  auto number = [&](double v) { return ir::constant(v, Type::real, where); };

  // The active state's index and its entry time.
  const int active = static_cast<int>(module.discrete_states.size());
  module.discrete_states.push_back({name + ".active", Type::real, number(initial),
                                    signal_ref(module, member("next"), where), nullptr, where});
  const ExprPtr active_ref = ir::reference({RefKind::discrete, active, 0}, Type::real, where);
  const int entered = static_cast<int>(module.discrete_states.size());
  module.discrete_states.push_back(
      {name + ".entered", Type::real, number(0), time,
       ir::binary(Op::not_equal, signal_ref(module, member("next"), where), active_ref, where),
       where});
  const ExprPtr entered_ref = ir::reference({RefKind::discrete, entered, 0}, Type::real, where);
  scope.set_definition(member("state"), active_ref, where);
  scope.set_definition(member("time_in_state"), ir::binary(Op::subtract, time, entered_ref, where),
                       where);
  std::vector<ExprPtr> in_state;
  for (std::size_t i = 0; i < syntax.states.size(); ++i) {
    const int s = member(syntax.states[i].name.name);
    ExprPtr is_active = ir::binary(Op::equal, active_ref, number(static_cast<double>(i)), where);
    in_state.push_back(is_active);
    if (s >= 0) scope.set_definition(s, is_active, located(file, syntax.states[i].name));
  }

  // Transitions: in each state, the first whose guard holds; otherwise stay.
  ExprPtr next = active_ref;
  for (std::size_t i = syntax.states.size(); i-- > 0;) {
    ExprPtr choice = active_ref;
    const auto& items = syntax.states[i].items;
    for (std::size_t k = items.size(); k-- > 0;) {
      const auto* t = boost::get<ast::Transition>(&items[k]);
      if (!t) continue;
      const int target = find_state(syntax, t->target.name);
      if (target < 0) {
        diagnostics.error(located(file, t->target),
                          "machine " + name + " has no state '" + t->target.name + "'" +
                              runtime::did_you_mean(t->target.name, state_names(syntax)));
        continue;
      }
      ExprPtr guard = scope.lower_signal_expression(t->condition, -1);
      if (!guard) continue;
      if (t->kind == "after") {
        if (guard->type != Type::real) {
          diagnostics.error(located(file, t->condition), "'after' needs a duration (s)");
          continue;
        }
        // Half a nanosecond of slack, so that `after 0.1 s` on a 1 ms grid takes exactly 100
        // steps rather than 101 when t - entered rounds to 0.09999999999999998.
        guard = ir::binary(Op::greater_equal,
                           ir::binary(Op::add, signal_ref(module, member("time_in_state"), where),
                                      number(kAfterTolerance), where),
                           guard, where);
      } else if (guard->type != Type::boolean) {
        diagnostics.error(located(file, t->condition),
                          "a transition's 'when' needs a bool condition, but this is real");
        continue;
      }
      choice = ir::select(guard, number(target), choice, located(file, *t));
    }
    next = ir::select(in_state[i], choice, next, where);
  }
  scope.set_definition(member("next"), next, where);

  // Outputs: the active state's equation, or the declaration's value.
  for (const auto& out : syntax.outputs) {
    const int signal = member(out.name.name);
    if (signal < 0 || out.kind != "output") continue;
    const Type type = module.signals[static_cast<std::size_t>(signal)].type;
    ExprPtr fallback = out.value ? scope.lower_signal_expression(*out.value, -1) : nullptr;
    ExprPtr value;  // the last state's value is the chain's final `else`
    bool complete = true;
    for (std::size_t i = syntax.states.size(); i-- > 0;) {
      ExprPtr here;
      for (const auto& item : syntax.states[i].items) {
        const auto* e = boost::get<ast::Equation>(&item);
        if (!e || e->target.parts.size() != 1 || e->target.parts[0].name != out.name.name) {
          continue;
        }
        if (here) {
          diagnostics.error(
              located(file, *e),
              "'" + out.name.name + "' is defined twice in state " + syntax.states[i].name.name);
          continue;
        }
        here = scope.lower_signal_expression(e->value, -1);
        if (here && type == Type::boolean && here->type != Type::boolean) {
          diagnostics.error(located(file, e->value),
                            "'" + out.name.name + "' is bool, but this is real");
          here = nullptr;
        }
      }
      if (!here) here = fallback;
      if (!here) {
        complete = false;
        diagnostics.error(located(file, syntax.states[i].name),
                          "state " + syntax.states[i].name.name + " of machine " + name +
                              " does not define output '" + out.name.name +
                              "', and it has no default ('output " + out.name.name +
                              ": real = value;')");
        continue;
      }
      value = value ? ir::select(in_state[i], here, value, here->location) : here;
    }
    // An incomplete output has been reported; a placeholder keeps it from being reported again.
    if (!complete || !value) value = ir::constant(0, type, where);
    scope.set_definition(signal, value, located(file, out.name));
  }
  // Equations in a state may define only the machine's outputs.
  for (const auto& state : syntax.states) {
    for (const auto& item : state.items) {
      const auto* e = boost::get<ast::Equation>(&item);
      if (!e) continue;
      const auto& parts = e->target.parts;
      bool is_output = false;
      for (const auto& out : syntax.outputs)
        is_output |= parts.size() == 1 && parts[0].name == out.name.name;
      if (!is_output) {
        diagnostics.error(located(file, e->target), "a state can define only outputs of machine " +
                                                        name + "; declare '" + parts[0].name +
                                                        "' with 'output' inside the machine");
      }
    }
  }
}

}  // namespace dyson::compiler::passes
