#include "compiler/passes/lower_instance.hpp"

#include "compiler/passes/lower_vector.hpp"
#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace dyson::compiler::passes {

using ir::SignalKind;
using ir::Type;

namespace {
// "no inputs", "1 input", "3 inputs".
std::string count_of(std::size_t n, const char* noun) {
  return (n == 0 ? std::string("no") : std::to_string(n)) + " " + noun + (n == 1 ? "" : "s");
}
const char* is_or_are(std::size_t n) {
  return n == 1 ? " is" : " are";
}
}  // namespace

void connect_instance(const SourceFile& file, Scope& scope, const ir::Module& parent,
                      ir::Instance& inst, const ast::Instance& syntax, Diagnostics& diagnostics) {
  auto at = [&](const x3::position_tagged& node) { return located(file, node); };
  const ir::Module* target = inst.module;
  inst.parameters.resize(target->parameters.size());
  inst.inputs.resize(target->signals.size());
  const std::vector<ast::Argument>& parameters =
      syntax.second ? syntax.first : std::vector<ast::Argument>{};
  const std::vector<ast::Argument>& inputs = syntax.second ? *syntax.second : syntax.first;
  const std::string what = inst.name + " (" + target->name + ")";

  // Parameters: by name or by position; missing ones take the module's default.
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const auto& a = parameters[i];
    int index = static_cast<int>(i);
    if (a.name) {
      index = target->find_parameter(a.name->name);
      if (index < 0) {
        std::vector<std::string_view> names;
        for (const auto& p : target->parameters) names.push_back(p.name);
        diagnostics.error(at(*a.name), target->name + " has no parameter '" + a.name->name + "'" +
                                           runtime::simulation::did_you_mean(a.name->name, names));
        continue;
      }
    } else if (index >= static_cast<int>(target->parameters.size())) {
      diagnostics.error(at(a), target->name + " takes " +
                                   count_of(target->parameters.size(), "parameter") + ", but " +
                                   std::to_string(parameters.size()) +
                                   is_or_are(parameters.size()) + " given");
      break;
    }
    auto& slot = inst.parameters[static_cast<std::size_t>(index)];
    if (slot) {
      diagnostics.error(at(a), "parameter '" +
                                   target->parameters[static_cast<std::size_t>(index)].name +
                                   "' of " + what + " is given twice");
      continue;
    }
    slot = scope.lower_constant(a.value, static_cast<int>(parent.parameters.size()));
    const auto& param = target->parameters[static_cast<std::size_t>(index)];
    if (slot && !converts_implicitly(slot->type, param.type)) {
      diagnostics.error(located(file, a.value),
                        "parameter '" + param.name + "' of " + what + " is " +
                            std::string(ir::type_name(param.type)) + ", but this is " +
                            std::string(ir::type_name(slot->type)));
      slot = ir::constant(0, param.type, slot->location);  // reported; not missing either
    }
  }
  for (std::size_t i = 0; i < target->parameters.size(); ++i) {
    if (!inst.parameters[i] && !target->parameters[i].default_value) {
      diagnostics.error(inst.location, "instance " + what + " needs parameter '" +
                                           target->parameters[i].name + "' (it has no default)");
    }
  }

  // Inputs: by name or by position (a vector input is one port); every input must be connected.
  struct Port {
    std::string name;
    int first = 0;
    int size = 0;  // 0: a scalar
  };
  std::vector<Port> ports;
  for (int s : target->inputs()) {
    const ir::VectorSignal* vector = target->vector_of(s);
    if (!vector) {
      ports.push_back({target->signals[static_cast<std::size_t>(s)].name, s, 0});
    } else if (vector->first == s) {
      ports.push_back({vector->name, s, vector->size});
    }
  }
  // A parameter given where the inputs are: with one list, that list is the inputs (the shape
  // of the fix, `Module(params)(inputs)`, is shown once, after the first such error).
  bool form_shown = false;
  const auto show_form = [&](SourceLocation where) {
    if (form_shown) return;
    form_shown = true;
    std::string params;
    for (const auto& a : inputs) {
      if (a.name && target->find_parameter(a.name->name) >= 0) {
        params += (params.empty() ? "" : ", ") + a.name->name + " = ...";
      }
    }
    if (params.empty()) params = "...";
    diagnostics.note(
        where, std::string(syntax.second ? "the first list sets parameters, the second "
                                           "connects inputs: '"
                                         : "with one list, the list is the inputs; parameters "
                                           "go in a list before it: '") +
                   target->name + "(" + params + ")(" + (ports.empty() ? "" : "...") + ")'");
  };
  // One mistake, one error: an input whose connection is wrong, or that a misnamed connection
  // probably meant, is not reported again as not connected.
  bool misnamed = false;
  std::vector<bool> connected(ports.size(), false);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto& a = inputs[i];
    std::size_t port = i;
    if (a.name) {
      const auto it = std::find_if(ports.begin(), ports.end(),
                                   [&](const Port& p) { return p.name == a.name->name; });
      if (it == ports.end()) {
        misnamed = true;
        if (target->find_parameter(a.name->name) >= 0) {
          diagnostics.error(at(*a.name), "'" + a.name->name + "' is a parameter of " +
                                             target->name + ", not an input");
          show_form(at(*a.name));
          continue;
        }
        std::vector<std::string_view> names;
        for (const auto& p : ports) names.push_back(p.name);
        std::string suggestion = runtime::simulation::did_you_mean(a.name->name, names);
        // An abbreviation, either way round, is as likely as a typo: 'velocity' for 'vel'.
        for (std::size_t k = 0; k < ports.size() && suggestion.empty(); ++k) {
          const std::string_view given = a.name->name, port_name = ports[k].name;
          if (!connected[k] && (given.starts_with(port_name) || port_name.starts_with(given))) {
            suggestion = "; did you mean '" + ports[k].name + "'?";
          }
        }
        diagnostics.error(at(*a.name),
                          target->name + " has no input '" + a.name->name + "'" + suggestion);
        continue;
      }
      port = static_cast<std::size_t>(it - ports.begin());
    } else if (i >= ports.size()) {
      diagnostics.error(at(a), target->name + " has " + count_of(ports.size(), "input") + ", but " +
                                   std::to_string(inputs.size()) + is_or_are(inputs.size()) +
                                   " connected");
      if (!syntax.second && !target->parameters.empty()) show_form(at(a));
      break;
    }
    const Port& p = ports[port];
    if (connected[port]) {
      diagnostics.error(at(a), "input '" + p.name + "' of " + what + " is connected twice");
      continue;
    }
    connected[port] = true;  // from here on, any error is this connection's own
    if (p.size > 0) {
      const int size = expression_size(scope, a.value);
      if (size < 0) continue;
      if (size > 0 && size != p.size) {
        diagnostics.error(located(file, a.value), "input '" + p.name + "' of " + what +
                                                      " is a vector of " + std::to_string(p.size) +
                                                      ", but a vector of " + std::to_string(size) +
                                                      " is connected");
        continue;
      }
    }
    // A vector port is connected element by element (a scalar is broadcast). A connection with
    // an error leaves its port's signals unset (the error stops the compile).
    for (int k = 0; k < std::max(p.size, 1); ++k) {
      const int signal = p.first + k;
      const int saved = std::exchange(scope.element, p.size > 0 ? k : -1);
      auto value = scope.lower_signal_expression(a.value, -1);
      scope.element = saved;
      if (!value) break;
      const Type expected = target->signals[static_cast<std::size_t>(signal)].type;
      if (!converts_implicitly(value->type, expected)) {
        diagnostics.error(located(file, a.value),
                          "input '" + p.name + "' of " + what + " is " +
                              std::string(ir::type_name(expected)) + ", but " +
                              (value->type == Type::real ? "a real" : "an int") + " is connected");
        break;
      }
      inst.inputs[static_cast<std::size_t>(signal)] = value;
    }
  }
  for (std::size_t i = 0; i < ports.size() && !misnamed; ++i) {
    if (!connected[i]) {
      diagnostics.error(inst.location,
                        "input '" + ports[i].name + "' of " + what + " is not connected");
    }
  }
}

}  // namespace dyson::compiler::passes
