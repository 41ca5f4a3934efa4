#include "runtime/fox/fox_settings.hpp"

#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <string>

namespace dyson::runtime::fox {

namespace {

[[noreturn]] void refuse(std::string_view unit, const std::string& message) {
  throw RunError("FOX unit '" + std::string(unit) + "': " + message);
}

// `value` as a T, refused unless it is a whole number T holds: a cast would otherwise truncate a
// fraction silently, or be undefined out of range.
template <typename T>
T whole(std::string_view unit, const std::string& what, double value) {
  if (!std::isfinite(value) || value != std::floor(value)) {
    refuse(unit, what + " = " + output::format_double(value) + " is not a whole number");
  }
  // digits: T's value bits, so 2^digits is one past its largest value (and exact as a double,
  // which max() is not for 64 bits).
  if (value < static_cast<double>(std::numeric_limits<T>::min()) ||
      value >= std::ldexp(1.0, std::numeric_limits<T>::digits)) {
    refuse(unit, what + " = " + output::format_double(value) + " is out of range (" +
                     std::to_string(std::numeric_limits<T>::min()) + " to " +
                     std::to_string(std::numeric_limits<T>::max()) + ")");
  }
  return static_cast<T>(value);
}

}  // namespace

std::optional<FoxSetting> find_fox_setting(std::string_view name) {
  const auto it = std::find_if(fox_setting_names.begin(), fox_setting_names.end(),
                               [&](const FoxSettingName& s) { return s.name == name; });
  if (it == fox_setting_names.end()) return std::nullopt;
  return it->setting;
}

std::string_view fox_setting_name(FoxSetting setting) {
  for (const FoxSettingName& s : fox_setting_names) {
    if (s.setting == setting) return s.name;
  }
  return "?";
}

FoxConfig fox_config(std::string_view unit, std::span<const FoxInputSetting> inputs,
                     std::span<const FoxSettingValue> settings, double dt, bool sample_and_hold) {
  FoxConfig config;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const FoxInputSetting& in = inputs[j];
    const std::string what = "input " + std::to_string(j + 1) + "'s resolution";
    config.inputs.push_back({in.min, in.max, whole<int>(unit, what, in.resolution)});
  }
  config.dt = dt;
  config.sample_and_hold = sample_and_hold;

  std::bitset<fox_setting_names.size()> given;
  for (const FoxSettingValue& s : settings) {
    const std::string name = "setting " + std::string(fox_setting_name(s.setting));
    const auto index = static_cast<std::size_t>(s.setting);
    if (given[index]) refuse(unit, name + " is given twice");
    given[index] = true;
    const double v = s.value;
    switch (s.setting) {
      case FoxSetting::n_a: config.num_association_units = whole<int>(unit, name, v); break;
      case FoxSetting::weights: config.num_weights = whole<std::size_t>(unit, name, v); break;
      case FoxSetting::t_max:
        config.profile = EligibilityProfile::second_order;
        config.time_constant = v;
        break;
      case FoxSetting::tau:
        config.profile = EligibilityProfile::first_order;
        config.time_constant = v;
        break;
      case FoxSetting::alpha1: config.alpha1 = v; break;
      case FoxSetting::alpha2: config.alpha2 = v; break;
      case FoxSetting::beta: config.beta = v; break;
      case FoxSetting::min: config.output_min = v; break;
      case FoxSetting::max: config.output_max = v; break;
      case FoxSetting::seed: config.seed = whole<std::uint64_t>(unit, name, v); break;
      case FoxSetting::gate_error:
        config.gating = v != 0 ? FoxGating::error : FoxGating::eligibility;
        break;
      case FoxSetting::gate_edge:
        config.gate_trigger = v != 0 ? FoxGateTrigger::rising_edge : FoxGateTrigger::level;
        break;
    }
  }
  // Either names the eligibility's one time constant; with both, which one counts would depend
  // on the order they are written in.
  if (given[static_cast<std::size_t>(FoxSetting::t_max)] &&
      given[static_cast<std::size_t>(FoxSetting::tau)]) {
    refuse(unit, "t_max (a second-order eligibility) and tau (a first-order one) are both given");
  }
  return config;
}

}  // namespace dyson::runtime::fox
