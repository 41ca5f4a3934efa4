#include "runtime/simulation/parameter_overrides.hpp"

#include <fmt/format.h>
#include <algorithm>

#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/name_suggestions.hpp"

namespace dyson::runtime::simulation {

ParameterOverrides::ParameterOverrides(std::span<const std::string> assignments) {
  for (const std::string& assignment : assignments) {
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos) {
      throw RunError(fmt::format("--set '{}': expected NAME=VALUE", assignment));
    }
    const std::string_view name = std::string_view(assignment).substr(0, equals);
    const std::string_view text = std::string_view(assignment).substr(equals + 1);
    if (name.empty()) {
      throw RunError(fmt::format("--set '{}': the parameter name is empty", assignment));
    }
    const auto value = output::parse_finite_double(text);
    if (!value) {
      throw RunError(
          fmt::format("--set '{}': the value '{}' is not a finite number", assignment, text));
    }
    const bool duplicate = std::any_of(overrides_.begin(), overrides_.end(),
                                       [&](const Override& o) { return o.name == name; });
    if (duplicate) throw RunError(fmt::format("--set: parameter '{}' is set twice", name));
    overrides_.push_back({std::string(name), *value});
  }
}

double ParameterOverrides::real(std::string_view qualified_name, double default_value) {
  double value = default_value;
  for (Override& o : overrides_) {
    if (o.name == qualified_name) {
      o.used = true;
      value = o.value;
    }
  }
  // A network may ask twice (bound again for a second run); list each parameter once.
  const bool known = std::any_of(parameters_.begin(), parameters_.end(),
                                 [&](const Parameter& p) { return p.name == qualified_name; });
  if (!known) parameters_.push_back({std::string(qualified_name), default_value, value});
  return value;
}

void ParameterOverrides::check_all_used() const {
  std::vector<std::string_view> known;
  for (const Parameter& p : parameters_) known.push_back(p.name);
  std::string message;
  for (const Override& o : overrides_) {
    if (o.used) continue;
    if (!message.empty()) message += "\n";
    message += fmt::format("unknown parameter '{}'{}", o.name, did_you_mean(o.name, known));
  }
  if (message.empty()) return;
  if (known.empty()) {
    message += " (the network has no parameters)";
  } else {
    message += " (--list-parameters lists them)";
  }
  throw RunError(message);
}

}  // namespace dyson::runtime::simulation
