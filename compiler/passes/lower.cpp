#include "compiler/passes/lower.hpp"

#include "compiler/passes/lower_expression.hpp"
#include "compiler/passes/lower_fox.hpp"
#include "compiler/passes/lower_instance.hpp"
#include "compiler/passes/lower_machine.hpp"
#include "compiler/passes/lower_plant.hpp"
#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>
#include <map>

namespace dyson::compiler::passes {

namespace {

using ir::SignalKind;
using ir::Type;

// The module-level structure: declarations, instances, the plant, and the equations that define
// signals and actuators. Expressions are lowered by ExpressionLowering (lower_expression.cpp).
class ModuleLowering {
 public:
  ModuleLowering(const SourceFile& file, const ast::Module& syntax, ir::Module& module,
                 const ir::Program& program, const PlantLoaders& loaders, Diagnostics& diagnostics,
                 const LibraryModuleFinder& find_module)
      : file_(file),
        syntax_(syntax),
        module_(module),
        program_(program),
        loaders_(loaders),
        find_module_(find_module),
        diagnostics_(diagnostics),
        scope_{file, module, diagnostics} {
    scope_.program = &program;
  }

  // Phase 1: what other modules need to know (parameters and ports with their types).
  void declare();
  // Phase 2: parameter defaults (instances in any module rely on them), then everything else.
  void define_parameters();
  void define();

 private:
  SourceLocation at(const x3::position_tagged& node) const { return located(file_, node); }
  bool claim_name(const ast::Identifier& name, const char* what);
  void declare_parameter(const ast::Parameter& p);
  void declare_rate(const ast::Number& rate);
  void declare_signal(const ast::Declaration& d);
  void declare_instance(const ast::Instance& syntax);
  void lower_plant(const ast::Plant& syntax);
  void lower_equation(const ast::Path& target, const ast::Expression& value, SourceLocation loc);
  void check_completeness();
  void warn_unused();

  const SourceFile& file_;
  const ast::Module& syntax_;
  ir::Module& module_;
  const ir::Program& program_;
  const PlantLoaders& loaders_;
  const LibraryModuleFinder& find_module_;
  Diagnostics& diagnostics_;
  Scope scope_;
  std::map<std::string, SourceLocation, std::less<>> declared_;
  std::unique_ptr<PlantBinding> plant_;
  // Per plant velocity coordinate: where its actuator is driven.
  std::vector<SourceLocation> actuator_drivers_;
  // Actuator equations, lowered once every equation is registered.
  struct PendingActuator {
    const ast::Expression* value;
    SourceLocation location;
    PlantBinding::ActuatorTarget target;
  };
  std::vector<PendingActuator> pending_actuators_;
};

bool ModuleLowering::claim_name(const ast::Identifier& name, const char* what) {
  const SourceLocation where = at(name);
  if (name.name.find("__") != std::string::npos || name.name.back() == '_') {
    diagnostics_.error(where, "the name '" + name.name +
                                  "' is reserved: names may not contain '__' or end with '_'");
    return false;
  }
  if (name.name == "time" || name.name == "pi") {
    diagnostics_.error(where, "'" + name.name + "' is a built-in name and cannot name a " + what);
    return false;
  }
  const auto [it, inserted] = declared_.emplace(name.name, where);
  if (!inserted) {
    diagnostics_.error(where, "'" + name.name + "' is already declared in " + module_.name);
    diagnostics_.note(it->second, "'" + name.name + "' was declared here");
    return false;
  }
  return true;
}

void ModuleLowering::declare_parameter(const ast::Parameter& p) {
  if (!claim_name(p.name, "parameter")) return;
  ir::Parameter param;
  param.name = p.name.name;
  param.location = at(p.name);
  if (p.type) {
    auto t = parse_type(file_, *p.type, diagnostics_, "parameters");
    if (!t) return;
    param.type = *t;
  }
  module_.parameters.push_back(std::move(param));
}

// `rate 100 Hz` or `rate 10 ms`: the period at which the module's discrete blocks step.
void ModuleLowering::declare_rate(const ast::Number& rate) {
  if (rate.unit.empty()) {
    diagnostics_.error(at(rate), "a sample rate needs a unit: 'rate " +
                                     std::to_string(static_cast<long long>(rate.value)) +
                                     " Hz' (a frequency) or 'rate 10 ms' (a period)");
    return;
  }
  if (!(rate.value > 0)) {
    diagnostics_.error(at(rate), "a sample rate must be positive");
    return;
  }
  module_.rate_period =
      rate.unit == "Hz" ? 1 / rate.value : (rate.unit == "ms" ? rate.value * 1e-3 : rate.value);
}

void ModuleLowering::declare_signal(const ast::Declaration& d) {
  if (!claim_name(d.name, "signal")) return;
  ir::Signal s;
  s.name = d.name.name;
  s.location = at(d.name);
  s.kind = d.kind == "input"    ? SignalKind::input
           : d.kind == "output" ? SignalKind::output
                                : SignalKind::local;
  if (d.type) {
    auto t = parse_type(file_, *d.type, diagnostics_);
    if (!t) return;
    s.type = *t;
  } else if (s.kind != SignalKind::local) {
    // Ports are the module's interface: other modules are checked against their types.
    diagnostics_.error(at(d.name), d.kind + " '" + s.name + "' needs a type, e.g. '" + d.kind +
                                       " " + s.name + ": real;'");
    return;
  } else if (!d.value) {
    diagnostics_.error(at(d.name), "signal '" + s.name +
                                       "' needs a type or a defining expression, e.g. 'signal " +
                                       s.name + ": real;'");
    return;
  } else {
    s.type = Type::real;  // refined from its definition in phase 2
    scope_.untyped.insert(static_cast<int>(module_.signals.size()));
  }
  if (s.kind == SignalKind::input && d.value) {
    diagnostics_.error(at(d), "input '" + s.name +
                                  "' cannot have a definition: the instance that uses the module "
                                  "connects it");
    return;
  }
  const int size = d.type ? static_cast<int>(d.type->size) : 0;
  if (size == 0) {
    module_.signals.push_back(std::move(s));
    return;
  }
  // Scalarised: the elements are signals of their own, `v[0]` ... `v[N-1]`.
  module_.vectors.push_back({s.name, static_cast<int>(module_.signals.size()), size, s.kind});
  for (int k = 0; k < size; ++k) {
    ir::Signal element = s;
    element.name = s.name + "[" + std::to_string(k) + "]";
    module_.signals.push_back(std::move(element));
  }
}

void ModuleLowering::declare() {
  module_.location = at(syntax_.name);
  module_.is_system = syntax_.kind == "system";
  if (syntax_.rate) declare_rate(*syntax_.rate);
  for (const auto& p : syntax_.parameters) declare_parameter(p);
  for (const auto& statement : syntax_.body) {
    if (const auto* d = boost::get<ast::Declaration>(&statement)) declare_signal(*d);
    if (const auto* m = boost::get<ast::Machine>(&statement)) {
      for (const auto& level : machine_hierarchy(*m)) {
        if (claim_name(level.syntax->name, "machine")) {
          declare_machine(file_, *level.syntax, module_, scope_, diagnostics_);
        }
      }
    }
    if (const auto* f = boost::get<ast::Fox>(&statement)) {
      if (claim_name(f->name, "FOX unit")) declare_fox(file_, *f, module_, scope_);
    }
  }
}

void ModuleLowering::define_parameters() {
  // Parameter defaults may use earlier parameters only, so they can be bound in order.
  for (std::size_t i = 0; i < syntax_.parameters.size(); ++i) {
    const auto& p = syntax_.parameters[i];
    const int index = module_.find_parameter(p.name.name);
    if (index < 0 || !p.default_value) continue;
    auto value = scope_.lower_constant(*p.default_value, index);
    auto& param = module_.parameters[static_cast<std::size_t>(index)];
    if (value && !converts_implicitly(value->type, param.type)) {
      diagnostics_.error(located(file_, *p.default_value),
                         conversion_message(param.name, param.type, value->type));
      continue;
    }
    if (value) param.default_value = value;
  }
  if (module_.is_system) {
    for (std::size_t i = 0; i < module_.parameters.size(); ++i) {
      if (!module_.parameters[i].default_value) {
        diagnostics_.error(module_.parameters[i].location,
                           "parameter '" + module_.parameters[i].name + "' of system " +
                               module_.name +
                               " needs a default value (it can be changed with --set)");
      }
    }
  }
}

void ModuleLowering::define() {
  // Instances and the plant first: equations read their outputs and sensors.
  for (const auto& statement : syntax_.body) {
    if (const auto* p = boost::get<ast::Plant>(&statement)) lower_plant(*p);
  }
  // All instances are named before any is connected: connections may read any instance.
  std::vector<const ast::Instance*> instance_syntax;
  for (const auto& statement : syntax_.body) {
    if (const auto* inst = boost::get<ast::Instance>(&statement)) {
      const std::size_t before = module_.instances.size();
      declare_instance(*inst);
      if (module_.instances.size() > before) instance_syntax.push_back(inst);
    }
  }
  // Every equation is registered before any expression is lowered, so that a signal declared
  // without a type has its definition ready when something reads it.
  for (const auto& statement : syntax_.body) {
    if (const auto* d = boost::get<ast::Declaration>(&statement)) {
      const int index = module_.find_signal(d->name.name);
      if (d->value && index >= 0 && scope_.definitions.count(index) == 0) {
        scope_.definitions.emplace(index, PendingDefinition{&*d->value, at(*d)});
      }
      const ir::VectorSignal* vector = module_.find_vector(d->name.name);
      if (d->value && vector && scope_.definitions.count(vector->first) == 0) {
        for (int k = 0; k < vector->size; ++k) {
          scope_.definitions.emplace(vector->first + k, PendingDefinition{&*d->value, at(*d), k});
        }
      }
    } else if (const auto* e = boost::get<ast::Equation>(&statement)) {
      if (e->index) {
        diagnostics_.error(at(*e), "an equation cannot define one element ('" +
                                       e->target.parts[0].name + "[" + std::to_string(*e->index) +
                                       "] = ...') yet; define the whole vector, e.g. '" +
                                       e->target.parts[0].name + " = [a, b, c];'");
        continue;
      }
      lower_equation(e->target, e->value, at(*e));
    }
  }
  for (std::size_t i = 0; i < instance_syntax.size(); ++i) {
    connect_instance(file_, scope_, module_, module_.instances[i], *instance_syntax[i],
                     diagnostics_);
  }
  for (const auto& statement : syntax_.body) {
    if (const auto* m = boost::get<ast::Machine>(&statement)) {
      for (const auto& level : machine_hierarchy(*m)) {
        const bool parent_declared =
            !level.parent.machine || scope_.member_blocks.count(level.parent.machine->name.name);
        if (parent_declared && scope_.member_blocks.count(level.syntax->name.name)) {
          define_machine(file_, *level.syntax, module_, scope_, diagnostics_, level.parent);
        }
      }
    }
    if (const auto* f = boost::get<ast::Fox>(&statement)) {
      if (scope_.member_blocks.count(f->name.name)) {
        define_fox(file_, *f, module_, scope_, diagnostics_);
      }
    }
  }
  for (const auto& a : pending_actuators_) {
    if (auto e = scope_.lower_signal_expression(*a.value, -1)) {
      module_.actuators.push_back({a.target.coordinate, a.target.name, e, a.location});
    }
  }
  // Definitions are lowered on demand (an untyped signal takes its definition's type), so the
  // order of equations in the text does not matter.
  for (auto& [index, pending] : scope_.definitions) scope_.define(index);
  check_completeness();
}

void ModuleLowering::lower_equation(const ast::Path& target, const ast::Expression& value,
                                    SourceLocation loc) {
  const auto& parts = target.parts;
  const std::string& head = parts[0].name;
  if (parts.size() == 1) {
    if (const ir::VectorSignal* vector = module_.find_vector(head)) {
      if (vector->kind == SignalKind::input) {
        diagnostics_.error(at(target), "cannot define input '" + head +
                                           "': inputs are driven by the instance that uses " +
                                           module_.name);
        return;
      }
      const auto [it, inserted] =
          scope_.definitions.emplace(vector->first, PendingDefinition{&value, loc, 0});
      if (!inserted) {
        diagnostics_.error(loc, "signal '" + head + "' is driven twice");
        diagnostics_.note(it->second.location, "it is first driven here");
        return;
      }
      for (int k = 1; k < vector->size; ++k) {
        scope_.definitions.emplace(vector->first + k, PendingDefinition{&value, loc, k});
      }
      return;
    }
    const int index = module_.find_signal(head);
    if (index < 0) {
      if (module_.find_parameter(head) >= 0) {
        diagnostics_.error(at(target), "cannot assign parameter '" + head +
                                           "': parameters are set by their default, by the "
                                           "instance, or with --set");
      } else {
        diagnostics_.error(at(target), "unknown signal '" + head + "'" +
                                           scope_.suggest_signal(head) +
                                           "; declare it with 'output' or 'signal'");
      }
      return;
    }
    const ir::Signal& s = module_.signals[static_cast<std::size_t>(index)];
    if (s.kind == SignalKind::input) {
      diagnostics_.error(at(target), "cannot define input '" + head +
                                         "': inputs are driven by the instance that uses " +
                                         module_.name);
      return;
    }
    const auto [it, inserted] = scope_.definitions.emplace(index, PendingDefinition{&value, loc});
    if (!inserted) {
      diagnostics_.error(loc, "signal '" + head + "' is driven twice");
      diagnostics_.note(it->second.location, "it is first driven here");
    }
    return;
  }
  if (module_.plant && head == module_.plant->name && parts.size() == 3) {
    const auto actuator = plant_->actuator(target);
    if (!actuator) return;
    auto& driver = actuator_drivers_[static_cast<std::size_t>(actuator->coordinate)];
    if (driver.valid()) {
      diagnostics_.error(loc, "actuator '" + head + "." + actuator->name + "' is driven twice");
      diagnostics_.note(driver, "it is first driven here");
      return;
    }
    driver = loc;
    pending_actuators_.push_back({&value, loc, *actuator});
    return;
  }
  if (scope_.unresolved.count(head)) return;  // its module: reported
  if (scope_.member_blocks.count(head) && parts.size() == 2) {
    const bool fox = std::any_of(syntax_.body.begin(), syntax_.body.end(), [&](const auto& st) {
      const auto* f = boost::get<ast::Fox>(&st);
      return f && f->name.name == head;
    });
    const std::string member = head + "." + parts[1].name;
    diagnostics_.error(
        at(target), fox ? "cannot assign '" + member + "': FOX unit " + head + " learns its output"
                        : "cannot assign '" + member + "' here: machine " + head +
                              " defines its members inside it (in a state, '" + parts[1].name +
                              " = ...;', or in an 'entry { ... }')");
    return;
  }
  const int inst = scope_.find_instance(head);
  if (inst >= 0 && parts.size() == 2) {
    diagnostics_.error(at(target), "cannot assign '" + head + "." + parts[1].name +
                                       "': connect an instance's inputs in its instance "
                                       "statement, e.g. 'instance " +
                                       head + " = Module(" + parts[1].name + " = ...);'");
    return;
  }
  diagnostics_.error(at(target), "cannot assign '" + head + "...': only signals of " +
                                     module_.name + " and plant actuators can be driven");
}

void ModuleLowering::check_completeness() {
  for (std::size_t i = 0; i < module_.signals.size(); ++i) {
    const auto& s = module_.signals[i];
    const ir::VectorSignal* vector = module_.vector_of(static_cast<int>(i));
    if (vector && vector->first != static_cast<int>(i)) continue;  // reported once, by name
    // A block's own signals (`m.state`, `m.next`) are left undefined only by an error reported
    // already (an unknown initial state): not a second mistake.
    if (s.name.find('.') != std::string::npos && diagnostics_.has_errors()) continue;
    if (s.kind != SignalKind::input && !s.definition &&
        scope_.definitions.count(static_cast<int>(i)) == 0) {
      diagnostics_.error(s.location,
                         std::string(s.kind == SignalKind::output ? "output" : "signal") + " '" +
                             (vector ? vector->name : s.name) + "' is never defined");
    }
  }
  // After an error, what is unread is more likely its consequence than a second mistake.
  if (!diagnostics_.has_errors()) warn_unused();
}

void ModuleLowering::warn_unused() {
  // Inputs and locals that nothing reads are likely mistakes (outputs are read by the parent or
  // the trace; hidden signals and machine members, whose names have a '.', are Dyson's own).
  std::vector<bool> read(module_.signals.size(), false);
  auto mark = [&](const ir::ExprPtr& e) {
    if (!e) return;
    ir::for_each_ref(*e, [&](const ir::Ref& r) {
      if (r.kind == ir::RefKind::signal) read[static_cast<std::size_t>(r.index)] = true;
    });
  };
  for (const auto& s : module_.signals) mark(s.definition);
  for (const auto& s : module_.states) {
    mark(s.derivative);
    mark(s.initial);
  }
  for (const auto& d : module_.discrete_states) {
    mark(d.next);
    mark(d.when);
  }
  for (const auto& inst : module_.instances) {
    for (const auto& e : inst.inputs) mark(e);
  }
  for (const auto& a : module_.actuators) mark(a.value);
  for (const auto& f : module_.foxes) {
    for (const auto& in : f.inputs) mark(in.value);
    mark(f.error);
    mark(f.gate);
    mark(f.hold);
  }
  // A vector is read when any of its elements is.
  for (const auto& v : module_.vectors) {
    const auto first = read.begin() + v.first;
    std::fill(first, first + v.size, std::any_of(first, first + v.size, [](bool b) { return b; }));
  }
  for (std::size_t i = 0; i < module_.signals.size(); ++i) {
    const auto& s = module_.signals[i];
    if (read[i] || s.kind == SignalKind::output || s.name.find('.') != std::string::npos) continue;
    const ir::VectorSignal* vector = module_.vector_of(static_cast<int>(i));
    if (vector && vector->first != static_cast<int>(i)) continue;
    diagnostics_.warning(s.location, std::string(s.kind == SignalKind::input ? "input" : "signal") +
                                         " '" + (vector ? vector->name : s.name) +
                                         "' is never read");
  }
}

void ModuleLowering::declare_instance(const ast::Instance& syntax) {
  if (!claim_name(syntax.name, "instance")) return;
  const ir::Module* target = program_.find(syntax.module.name);
  if (!target) {
    std::vector<std::string_view> names;
    for (const auto& m : program_.modules) {
      if (!m->is_system) names.push_back(m->name);
    }
    diagnostics_.error(at(syntax.module),
                       "unknown module '" + syntax.module.name + "'" +
                           runtime::simulation::did_you_mean(syntax.module.name, names));
    if (const auto library =
            find_module_ ? find_module_(syntax.module.name, file_) : std::nullopt) {
      diagnostics_.note(at(syntax.module), syntax.module.name + " is defined in " + *library +
                                               ": add 'import \"" + *library +
                                               "\";' at the top of this file");
    }
    // What reads or connects it would only repeat this error.
    scope_.unresolved.insert(syntax.name.name);
    return;
  }
  if (target == &module_) {
    diagnostics_.error(at(syntax.module), "module " + module_.name + " cannot contain itself");
    return;
  }
  if (target->is_system) {
    diagnostics_.error(at(syntax.module), "'" + target->name +
                                              "' is a system, not a module: systems cannot be "
                                              "instantiated");
    return;
  }
  ir::Instance inst;
  inst.name = syntax.name.name;
  inst.module = target;
  inst.location = at(syntax.name);
  module_.instances.push_back(std::move(inst));
}

void ModuleLowering::lower_plant(const ast::Plant& syntax) {
  if (!module_.is_system) {
    diagnostics_.error(
        at(syntax), "a plant can only be bound in a system, and " + module_.name + " is a module");
    return;
  }
  if (module_.plant) {
    diagnostics_.error(at(syntax), "system " + module_.name +
                                       " already has a plant; one plant per system is supported");
    return;
  }
  if (!claim_name(syntax.name, "plant")) return;
  plant_ = PlantBinding::load(file_, syntax, loaders_, diagnostics_);
  if (!plant_) {
    scope_.unresolved.insert(syntax.name.name);
    return;
  }
  module_.plant = plant_->take_plant();
  actuator_drivers_.assign(static_cast<std::size_t>(module_.plant->num_velocities),
                           SourceLocation{});
  scope_.plant = plant_.get();

  for (const auto& setting : syntax.settings) {
    const auto target = plant_->setting(setting.target);
    if (!target) continue;
    auto value = scope_.lower_constant(setting.value, static_cast<int>(module_.parameters.size()));
    if (!value) continue;
    auto& joint = module_.plant->joints[static_cast<std::size_t>(target->joint)];
    auto& slot = joint.initial[static_cast<std::size_t>(target->slot)];
    if (slot) {
      diagnostics_.error(at(setting), "'" + joint.name + "." +
                                          ir::initial_settings(
                                              joint.kind)[static_cast<std::size_t>(target->slot)] +
                                          "' is set twice");
      continue;
    }
    slot = value;
  }
}

}  // namespace

ir::Program lower(const std::vector<ParsedFile>& files, const PlantLoaders& loaders,
                  Diagnostics& diagnostics, const LibraryModuleFinder& find_module) {
  ir::Program program;
  struct Pending {
    const SourceFile* file;
    const ast::Module* syntax;
    ir::Module* module;
  };
  std::vector<Pending> pending;
  for (const auto& f : files) {
    for (const auto& item : f.syntax.items) {
      const auto* m = boost::get<ast::Module>(&item);
      if (!m) continue;
      if (const ir::Module* existing = program.find(m->name.name)) {
        diagnostics.error(located(*f.source, m->name),
                          "module '" + m->name.name + "' is defined twice");
        diagnostics.note(existing->location, "it is first defined here");
        continue;
      }
      auto module = std::make_unique<ir::Module>();
      module->name = m->name.name;
      module->location = located(*f.source, m->name);
      pending.push_back({f.source, m, module.get()});
      program.modules.push_back(std::move(module));
    }
  }
  // File-level constants first, in order: each may use the ones before it.
  for (const auto& f : files) {
    for (const auto& item : f.syntax.items) {
      const auto* c = boost::get<ast::Constant>(&item);
      if (!c) continue;
      const SourceLocation where = located(*f.source, c->name);
      if (const ir::Constant* existing = program.find_constant(c->name.name)) {
        diagnostics.error(where, "constant '" + c->name.name + "' is defined twice");
        diagnostics.note(existing->location, "it is first defined here");
        continue;
      }
      ir::Module scratch;
      Scope scope(*f.source, scratch, diagnostics);
      scope.program = &program;
      ir::ExprPtr value = scope.lower_constant(c->value, 0);
      if (!value) continue;
      if (c->type) {
        const auto t = parse_type(*f.source, *c->type, diagnostics, "constants");
        if (t && !converts_implicitly(value->type, *t)) {
          diagnostics.error(where, "constant '" + c->name.name + "' is " +
                                       std::string(ir::type_name(*t)) + ", but its value is " +
                                       std::string(ir::type_name(value->type)));
          continue;
        }
      }
      program.constants.push_back({c->name.name, value, where});
    }
  }
  std::vector<std::unique_ptr<ModuleLowering>> lowerings;
  for (const auto& p : pending) {
    lowerings.push_back(std::make_unique<ModuleLowering>(*p.file, *p.syntax, *p.module, program,
                                                         loaders, diagnostics, find_module));
    lowerings.back()->declare();
  }
  for (auto& l : lowerings) l->define_parameters();
  for (auto& l : lowerings) l->define();
  return program;
}

}  // namespace dyson::compiler::passes
