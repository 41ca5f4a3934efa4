#include "compiler/passes/lower_fox.hpp"

#include "runtime/fox/fox_settings.hpp"
#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>

namespace dyson::compiler::passes {

namespace {

using ir::ExprPtr;
using ir::RefKind;
using ir::Type;

}  // namespace

void declare_fox(const SourceFile& file, const ast::Fox& syntax, ir::Module& module, Scope& scope) {
  scope.member_blocks.insert(syntax.name.name);
  ir::Signal y;
  y.name = syntax.name.name + ".y";
  y.kind = ir::SignalKind::local;
  y.type = Type::real;
  y.location = y.definition_location = located(file, syntax.name);
  module.signals.push_back(std::move(y));
}

void define_fox(const SourceFile& file, const ast::Fox& syntax, ir::Module& module, Scope& scope,
                Diagnostics& diagnostics) {
  const std::string& name = syntax.name.name;
  const SourceLocation where = located(file, syntax.name);
  const int all_parameters = static_cast<int>(module.parameters.size());
  ir::FoxBlock fox;
  fox.name = name;
  fox.location = where;
  bool ok = true;

  for (const auto& a : syntax.settings) {
    if (!a.name) {
      diagnostics.error(located(file, a), "FOX settings are named, e.g. 'fox " + name +
                                              "(t_max = 0.4 s, alpha2 = 0.0005)'");
      ok = false;
      continue;
    }
    // The runtime's table (fox_settings.hpp): the names fox_config() takes.
    const auto& settings = runtime::fox::fox_setting_names;
    const auto it = std::find_if(settings.begin(), settings.end(),
                                 [&](const auto& s) { return s.name == a.name->name; });
    if (it == settings.end()) {
      std::vector<std::string_view> names;
      for (const auto& s : settings) names.push_back(s.name);
      diagnostics.error(located(file, *a.name),
                        "a FOX unit has no setting '" + a.name->name + "'" +
                            runtime::simulation::did_you_mean(a.name->name, names));
      ok = false;
      continue;
    }
    for (const auto& [given, value] : fox.settings) {
      if (given == a.name->name) {
        diagnostics.error(located(file, *a.name), "setting '" + given + "' is given twice");
        ok = false;
      }
      // fox_config() refuses the two as well; here the mistake is shown where it is written.
      if ((given == "t_max" && a.name->name == "tau") ||
          (given == "tau" && a.name->name == "t_max")) {
        diagnostics.error(located(file, *a.name),
                          "FOX unit " + name + " has both t_max (a second-order eligibility) " +
                              "and tau (a first-order one): give one");
        ok = false;
      }
    }
    ExprPtr value = scope.lower_constant(a.value, all_parameters);
    if (!value) {
      ok = false;
      continue;
    }
    if (it->boolean && value->type != Type::boolean) {
      diagnostics.error(located(file, a.value), "setting '" + a.name->name + "' is bool");
      ok = false;
      continue;
    }
    fox.settings.emplace_back(a.name->name, value);
  }

  auto clause = [&](const ast::FoxClause& c, ExprPtr& slot, Type type) {
    if (slot) {
      diagnostics.error(located(file, c), "'" + c.kind + "' is given twice in FOX unit " + name);
      ok = false;
      return;
    }
    ExprPtr value = scope.lower_signal_expression(c.value, -1);
    if (!value) {
      ok = false;
      return;
    }
    if (type == Type::boolean && value->type != Type::boolean) {
      diagnostics.error(located(file, c.value),
                        "a FOX unit's '" + c.kind + "' is a bool condition, but this is real");
      ok = false;
      return;
    }
    slot = value;
  };
  bool has_inputs = false;
  for (const auto& item : syntax.items) {
    if (const auto* inputs = boost::get<ast::FoxInputs>(&item)) {
      if (has_inputs) {
        diagnostics.error(located(file, *inputs), "FOX unit " + name + " lists its inputs twice");
        ok = false;
        continue;
      }
      has_inputs = true;
      for (const auto& in : inputs->inputs) {
        ir::FoxBlock::Input input{scope.lower_signal_expression(in.value, -1),
                                  scope.lower_constant(in.min, all_parameters),
                                  scope.lower_constant(in.max, all_parameters),
                                  scope.lower_constant(in.resolution, all_parameters)};
        if (!input.value || !input.min || !input.max || !input.resolution) {
          ok = false;
          continue;
        }
        fox.inputs.push_back(std::move(input));
      }
    } else {
      const auto& c = boost::get<ast::FoxClause>(item);
      if (c.kind == "gate") clause(c, fox.gate, Type::boolean);
      if (c.kind == "error") clause(c, fox.error, Type::real);
      if (c.kind == "hold") clause(c, fox.hold, Type::boolean);
    }
  }
  if (!has_inputs) {
    diagnostics.error(where, "FOX unit " + name + " needs its inputs: 'inputs x in [0, 1] / 100;'");
    ok = false;
  }
  if (!fox.error) {
    diagnostics.error(where, "FOX unit " + name + " needs an error: 'error e;'");
    ok = false;
  }
  if (!fox.gate) fox.gate = ir::constant(1, Type::boolean, where);  // always open

  // Its output is a discrete state: recalled at each step boundary, held through the step.
  const int output = module.find_signal(name + ".y");
  if (!ok || output < 0) {
    if (output >= 0) scope.set_definition(output, ir::constant(0, Type::real, where), where);
    return;
  }
  fox.output = static_cast<int>(module.discrete_states.size());
  const auto zero = ir::constant(0, Type::real, where);
  module.discrete_states.push_back({name + ".output", Type::real, zero, zero, nullptr, where,
                                    static_cast<int>(module.foxes.size())});
  scope.set_definition(output, ir::reference({RefKind::discrete, fox.output, 0}, Type::real, where),
                       where);
  module.foxes.push_back(std::move(fox));
}

}  // namespace dyson::compiler::passes
