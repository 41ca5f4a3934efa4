#include "compiler/passes/lower_machine.hpp"

#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>
#include <cctype>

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

void collect_hierarchy(const ast::Machine& machine, MachineParent parent,
                       std::vector<MachineInHierarchy>& out) {
  out.push_back({&machine, parent});
  for (std::size_t i = 0; i < machine.states.size(); ++i) {
    for (const auto& item : machine.states[i].items) {
      if (const auto* nested = boost::get<x3::forward_ast<ast::Machine>>(&item)) {
        collect_hierarchy(nested->get(), {&machine, static_cast<int>(i)}, out);
      }
    }
  }
}

}  // namespace

std::vector<MachineInHierarchy> machine_hierarchy(const ast::Machine& top) {
  std::vector<MachineInHierarchy> out;
  collect_hierarchy(top, {}, out);
  return out;
}

void declare_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                     Scope& scope, Diagnostics& diagnostics) {
  const std::string& name = syntax.name.name;
  const SourceLocation where = located(file, syntax.name);
  scope.member_blocks.insert(name);
  std::set<std::string> members{"state", "time_in_state", "next", "entering"};
  for (const auto& member : syntax.members) {
    if (member.kind == "input") {
      diagnostics.error(located(file, member),
                        "a machine declares outputs and signals, not inputs "
                        "('output " +
                            member.name.name + ": real;')");
      continue;
    }
    if (!member.type) {
      diagnostics.error(located(file, member.name), "machine " + member.kind + " '" +
                                                        member.name.name +
                                                        "' needs a type, e.g. '" + member.kind +
                                                        " " + member.name.name + ": real;'");
      continue;
    }
    auto type = parse_type(file, *member.type, diagnostics, "machine members");
    if (!type) continue;
    if (member.name.name == "time" || member.name.name == "pi") {
      diagnostics.error(located(file, member.name),
                        "'" + member.name.name + "' is a built-in name and cannot name a member");
      continue;
    }
    if (!members.insert(member.name.name).second) {
      diagnostics.error(located(file, member.name),
                        "machine " + name + " already has a member '" + member.name.name + "'");
      continue;
    }
    add_signal(module, name + "." + member.name.name, *type, located(file, member.name));
    if (member.kind == "signal") scope.private_members.insert(name + "." + member.name.name);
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

namespace {

// One machine's lowering once its signals are declared: transitions, then members.
class MachineDefinition {
 public:
  MachineDefinition(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                    Scope& scope, Diagnostics& diagnostics, const MachineParent& parent)
      : parent_(parent),
        file_(file),
        syntax_(syntax),
        module_(module),
        scope_(scope),
        diagnostics_(diagnostics),
        name_(syntax.name.name),
        where_(located(file, syntax.name)) {}

  void run() {
    const int initial = find_state(syntax_, syntax_.initial.name);
    if (initial < 0) {
      diagnostics_.error(
          located(file_, syntax_.initial),
          "machine " + name_ + " has no state '" + syntax_.initial.name + "'" +
              runtime::simulation::did_you_mean(syntax_.initial.name, state_names(syntax_)));
      return;
    }
    // The machine's signals are read inside it by their bare names.
    for (const auto& m : syntax_.members) {
      if (m.kind != "signal" || member(m.name.name) < 0) continue;
      if (hides_module_name(m.name)) continue;
      scope_.local_names[m.name.name] = member(m.name.name);
    }
    scope_.active_machine = name_;
    record_diagram(initial);
    if (parent_.machine) define_parent_conditions();
    define_state(initial);
    define_transitions();
    for (const auto& m : syntax_.members) {
      if (m.kind == "input" || member(m.name.name) < 0) continue;
      if (is_variable(m.name.name)) {
        define_variable(m);
      } else {
        define_per_state(m);
      }
    }
    check_targets();
    scope_.local_names.clear();
    scope_.active_machine.clear();
  }

 private:
  int member(const std::string& n) const { return module_.find_signal(name_ + "." + n); }
  ExprPtr number(double v) const { return ir::constant(v, Type::real, where_); }
  SourceLocation at(const x3::position_tagged& node) const { return located(file_, node); }

  bool hides_module_name(const ast::Identifier& id) {
    const std::string& n = id.name;
    const bool taken = module_.find_signal(n) >= 0 || module_.find_parameter(n) >= 0 ||
                       scope_.find_instance(n) >= 0 || scope_.member_blocks.count(n) > 0 ||
                       (scope_.program && scope_.program->find_constant(n));
    if (taken) {
      diagnostics_.error(at(id), "machine signal '" + n + "' would hide the '" + n + "' of " +
                                     module_.name + "; rename one of them");
    }
    return taken;
  }

  // The states and transitions for `dyson graph`, guards as written (up to the ';').
  void record_diagram(int initial) {
    ir::MachineDiagram diagram;
    diagram.name = name_;
    diagram.initial = initial;
    if (parent_.machine) {
      diagram.parent = parent_.machine->name.name;
      diagram.parent_state = parent_.state;
    }
    const std::string& text = file_.text();
    for (std::size_t i = 0; i < syntax_.states.size(); ++i) {
      diagram.states.push_back(syntax_.states[i].name.name);
      for (const auto& item : syntax_.states[i].items) {
        const auto* t = boost::get<ast::Transition>(&item);
        if (!t) continue;
        const int target = find_state(syntax_, t->target.name);
        if (target < 0) continue;  // reported by define_transitions()
        const auto begin = static_cast<std::size_t>(std::max(t->condition.id_first, 0));
        const std::size_t end = std::min(text.find(';', begin), text.size());
        std::string guard;
        for (std::size_t k = begin; k < end; ++k) {  // whitespace runs become one space
          const bool space = std::isspace(static_cast<unsigned char>(text[k])) != 0;
          if (!space)
            guard += text[k];
          else if (!guard.empty() && guard.back() != ' ')
            guard += ' ';
        }
        while (!guard.empty() && guard.back() == ' ') guard.pop_back();
        diagram.transitions.push_back({static_cast<int>(i), target, t->kind + " " + guard});
      }
    }
    module_.machines.push_back(std::move(diagram));
  }

  // A nested machine's conditions, from its parent's signals: `running_` while the parent is in
  // the state, `restart_` at the boundary where the parent enters it.
  void define_parent_conditions() {
    const std::string& parent = parent_.machine->name.name;
    const auto& state = parent_.machine->states[static_cast<std::size_t>(parent_.state)];
    const int in_state = module_.find_signal(parent + "." + state.name.name);
    const int next = module_.find_signal(parent + ".next");
    if (in_state < 0 || next < 0) return;  // the parent's declaration failed (reported)
    running_ = signal_ref(module_, in_state, where_);
    restart_ = ir::binary(Op::logical_and,
                          ir::binary(Op::equal, signal_ref(module_, next, where_),
                                     number(static_cast<double>(parent_.state)), where_),
                          ir::unary(Op::logical_not, running_, where_), where_);
  }

  // `changes` (the active state changes at this boundary), or a restart by the parent.
  ExprPtr or_restart(ExprPtr changes) const {
    return restart_ ? ir::binary(Op::logical_or, std::move(changes), restart_, where_) : changes;
  }

  // The active state's index, its entry time, and the signals that read them.
  void define_state(int initial) {
    initial_ = initial;
    const auto time = ir::reference({RefKind::time, 0, 0}, Type::real, where_);
    const int active = static_cast<int>(module_.discrete_states.size());
    module_.discrete_states.push_back({name_ + ".active", Type::real, number(initial),
                                       signal_ref(module_, member("next"), where_), nullptr,
                                       where_});
    active_ = ir::reference({RefKind::discrete, active, 0}, Type::real, where_);
    const int entered = static_cast<int>(module_.discrete_states.size());
    module_.discrete_states.push_back(
        {name_ + ".entered", Type::real, number(0), time,
         or_restart(ir::binary(Op::not_equal, signal_ref(module_, member("next"), where_), active_,
                               where_)),
         where_});
    const ExprPtr entered_ref = ir::reference({RefKind::discrete, entered, 0}, Type::real, where_);
    scope_.set_definition(member("state"), active_, where_);
    scope_.set_definition(member("time_in_state"),
                          ir::binary(Op::subtract, time, entered_ref, where_), where_);
    for (std::size_t i = 0; i < syntax_.states.size(); ++i) {
      const int s = member(syntax_.states[i].name.name);
      ExprPtr is_active = ir::binary(Op::equal, active_, number(static_cast<double>(i)), where_);
      in_state_.push_back(is_active);
      if (s >= 0) scope_.set_definition(s, is_active, located(file_, syntax_.states[i].name));
    }
  }

  // Transitions: in each state, the first whose guard holds; otherwise stay.
  void define_transitions() {
    ExprPtr next = active_;
    for (std::size_t i = syntax_.states.size(); i-- > 0;) {
      ExprPtr choice = active_;
      const auto& items = syntax_.states[i].items;
      for (std::size_t k = items.size(); k-- > 0;) {
        const auto* t = boost::get<ast::Transition>(&items[k]);
        if (!t) continue;
        const int target = find_state(syntax_, t->target.name);
        if (target < 0) {
          diagnostics_.error(
              located(file_, t->target),
              "machine " + name_ + " has no state '" + t->target.name + "'" +
                  runtime::simulation::did_you_mean(t->target.name, state_names(syntax_)));
          continue;
        }
        ExprPtr guard = scope_.lower_signal_expression(t->condition, -1);
        if (!guard) continue;
        if (t->kind == "after") {
          if (guard->type == Type::boolean) {
            diagnostics_.error(located(file_, t->condition), "'after' needs a duration (s)");
            continue;
          }
          // Half a nanosecond of slack, so that `after 0.1 s` on a 1 ms grid takes exactly 100
          // steps rather than 101 when t - entered rounds to 0.09999999999999998.
          guard =
              ir::binary(Op::greater_equal,
                         ir::binary(Op::add, signal_ref(module_, member("time_in_state"), where_),
                                    number(kAfterTolerance), where_),
                         guard, where_);
        } else if (guard->type != Type::boolean) {
          diagnostics_.error(located(file_, t->condition),
                             "a transition's 'when' needs a bool condition, but this is real");
          continue;
        }
        choice =
            ir::select(time_in_state_here(guard, i), number(target), choice, located(file_, *t));
      }
      next = ir::select(in_state_[i], choice, next, where_);
    }
    // Nested: transitions only while the parent is in its state; the parent's entry restarts it.
    if (running_) next = ir::select(running_, next, active_, where_);
    if (restart_) next = ir::select(restart_, number(static_cast<double>(initial_)), next, where_);
    scope_.set_definition(member("next"), next, where_);
  }

  // `guard` of state i with its time in state counted in state i only (0 elsewhere), the same
  // value where the guard is read: a timer (`after d`, `time_in_state >= d`) is then a time
  // event in its own state and no event while the machine is elsewhere.
  ExprPtr time_in_state_here(const ExprPtr& guard, std::size_t i) const {
    const int time_in_state = member("time_in_state");
    const ExprPtr here =
        ir::select(in_state_[i], signal_ref(module_, time_in_state, where_), number(0), where_);
    return ir::substitute(guard, [&](const ir::Ref& r, const ir::Expr& node) -> ExprPtr {
      if (r.kind == RefKind::signal && r.index == time_in_state) return here;
      return std::make_shared<ir::Expr>(node);
    });
  }

  // A member assigned in an entry action is a variable: it holds its value between entries.
  bool is_variable(const std::string& n) const {
    for (const auto& state : syntax_.states) {
      for (const auto& item : state.items) {
        const auto* entry = boost::get<ast::EntryAction>(&item);
        if (!entry) continue;
        for (const auto& a : entry->assignments) {
          if (a.target.parts.size() == 1 && a.target.parts[0].name == n) return true;
        }
      }
    }
    return false;
  }

  // `m.entering`: true at the boundary where a state is entered, the first one included (the
  // initial state is entered at the first step boundary, unless the machine leaves it at once).
  ExprPtr entering() {
    if (entering_) return entering_;
    const int s = add_signal(module_, name_ + ".entering", Type::boolean, where_);
    const auto started = ir::reference({RefKind::started, 0, 0}, Type::boolean, where_);
    scope_.set_definition(
        s,
        or_restart(ir::binary(
            Op::logical_or,
            ir::binary(Op::not_equal, signal_ref(module_, member("next"), where_), active_, where_),
            ir::unary(Op::logical_not, started, where_), where_)),
        where_);
    entering_ = signal_ref(module_, s, where_);
    return entering_;
  }

  // A variable: a discrete state that takes the entered state's assignment at that boundary.
  void define_variable(const ast::Declaration& declaration) {
    const std::string& n = declaration.name.name;
    const int signal = member(n);
    const Type type = module_.signals[static_cast<std::size_t>(signal)].type;
    // After an error a placeholder keeps the member from being reported again as undefined.
    const auto placeholder = [&] {
      scope_.set_definition(signal, ir::constant(0, type, where_), at(declaration.name));
    };
    if (!declaration.value) {
      diagnostics_.error(at(declaration.name),
                         "'" + n + "' is assigned on entry, so it is a variable of machine " +
                             name_ + " and needs an initial value, e.g. '" + declaration.kind +
                             " " + n + ": real = 0;'");
      placeholder();
      return;
    }
    ExprPtr initial =
        scope_.lower_constant(*declaration.value, static_cast<int>(module_.parameters.size()));
    if (!initial) {
      placeholder();
      return;
    }
    if (!converts_implicitly(initial->type, type)) {
      diagnostics_.error(at(*declaration.value), conversion_message(n, type, initial->type));
      placeholder();
      return;
    }
    const int index = static_cast<int>(module_.discrete_states.size());
    module_.discrete_states.push_back(
        {name_ + "." + n + ".state", type, initial, nullptr, entering(), at(declaration.name)});
    const ExprPtr held = ir::reference({RefKind::discrete, index, 0}, type, at(declaration.name));
    const ExprPtr next_state = signal_ref(module_, member("next"), where_);
    ExprPtr next = held;
    for (std::size_t i = syntax_.states.size(); i-- > 0;) {
      ExprPtr here;
      for (const auto& item : syntax_.states[i].items) {
        const auto* entry = boost::get<ast::EntryAction>(&item);
        if (!entry) continue;
        for (const auto& a : entry->assignments) {
          if (a.target.parts.size() != 1 || a.target.parts[0].name != n) continue;
          if (here) {
            diagnostics_.error(at(a), "'" + n + "' is assigned twice on entry to state " +
                                          syntax_.states[i].name.name);
            continue;
          }
          here = scope_.lower_signal_expression(a.value, -1);
          if (here && !converts_implicitly(here->type, type)) {
            diagnostics_.error(at(a.value), conversion_message(n, type, here->type));
            here = nullptr;
          }
        }
      }
      if (!here) continue;
      next = ir::select(ir::binary(Op::equal, next_state, number(static_cast<double>(i)), where_),
                        here, next, here->location);
    }
    module_.discrete_states[static_cast<std::size_t>(index)].next = next;
    scope_.set_definition(signal, held, at(declaration.name));
    // An equation in a state would make it a per-state value as well: one or the other.
    for (const auto& state : syntax_.states) {
      for (const auto& item : state.items) {
        const auto* e = boost::get<ast::Equation>(&item);
        if (e && e->target.parts.size() == 1 && e->target.parts[0].name == n) {
          diagnostics_.error(at(*e), "'" + n + "' is assigned on entry, so it is a variable of " +
                                         "machine " + name_ +
                                         "; it cannot also be defined in state " + state.name.name);
        }
      }
    }
  }

  // A per-state member: the active state's equation, or the declaration's value.
  void define_per_state(const ast::Declaration& declaration) {
    const std::string& n = declaration.name.name;
    const int signal = member(n);
    const Type type = module_.signals[static_cast<std::size_t>(signal)].type;
    ExprPtr fallback =
        declaration.value ? scope_.lower_signal_expression(*declaration.value, -1) : nullptr;
    ExprPtr value;  // the last state's value is the chain's final `else`
    bool complete = true;
    for (std::size_t i = syntax_.states.size(); i-- > 0;) {
      ExprPtr here;
      for (const auto& item : syntax_.states[i].items) {
        const auto* e = boost::get<ast::Equation>(&item);
        if (!e || e->target.parts.size() != 1 || e->target.parts[0].name != n) continue;
        if (here) {
          diagnostics_.error(
              at(*e), "'" + n + "' is defined twice in state " + syntax_.states[i].name.name);
          continue;
        }
        here = scope_.lower_signal_expression(e->value, -1);
        if (here && !converts_implicitly(here->type, type)) {
          diagnostics_.error(at(e->value), conversion_message(n, type, here->type));
          here = nullptr;
        }
      }
      if (!here) here = fallback;
      if (!here) {
        complete = false;
        diagnostics_.error(located(file_, syntax_.states[i].name),
                           "state " + syntax_.states[i].name.name + " of machine " + name_ +
                               " does not define " + declaration.kind + " '" + n +
                               "', and it has no default ('" + declaration.kind + " " + n +
                               ": real = value;')");
        continue;
      }
      value = value ? ir::select(in_state_[i], here, value, here->location) : here;
    }
    // An incomplete member has been reported; a placeholder keeps it from being reported again.
    if (!complete || !value) value = ir::constant(0, type, where_);
    scope_.set_definition(signal, value, at(declaration.name));
  }

  // Equations and entry assignments in a state may define only the machine's members.
  void check_targets() {
    auto check = [&](const ast::Equation& e, const char* how) {
      const auto& parts = e.target.parts;
      if (e.index) {
        diagnostics_.error(at(e.target), "machine members are scalars: '" + parts[0].name + "[" +
                                             std::to_string(*e.index) + "]' cannot be assigned");
        return;
      }
      bool is_member = false;
      for (const auto& m : syntax_.members) {
        is_member |= m.kind != "input" && parts.size() == 1 && parts[0].name == m.name.name;
      }
      if (!is_member) {
        diagnostics_.error(at(e.target), std::string("a state can ") + how +
                                             " only members of machine " + name_ + "; declare '" +
                                             parts[0].name +
                                             "' with 'output' or 'signal' inside "
                                             "the machine");
      }
    };
    for (const auto& state : syntax_.states) {
      for (const auto& item : state.items) {
        if (const auto* e = boost::get<ast::Equation>(&item)) check(*e, "define");
        if (const auto* entry = boost::get<ast::EntryAction>(&item)) {
          for (const auto& a : entry->assignments) check(a, "assign");
        }
      }
    }
  }

  const MachineParent parent_;
  ExprPtr running_, restart_;  // nested machines only
  int initial_ = 0;
  const SourceFile& file_;
  const ast::Machine& syntax_;
  ir::Module& module_;
  Scope& scope_;
  Diagnostics& diagnostics_;
  const std::string name_;
  const SourceLocation where_;
  ExprPtr active_;
  ExprPtr entering_;
  std::vector<ExprPtr> in_state_;
};

}  // namespace

void define_machine(const SourceFile& file, const ast::Machine& syntax, ir::Module& module,
                    Scope& scope, Diagnostics& diagnostics, const MachineParent& parent) {
  MachineDefinition(file, syntax, module, scope, diagnostics, parent).run();
}

}  // namespace dyson::compiler::passes
