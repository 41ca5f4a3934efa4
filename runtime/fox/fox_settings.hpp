// The settings of a DND `fox` block (docs/language.md, "FOX learning units") and the one rule that
// turns their values into a FoxConfig. The compiler checks a block's setting names against this
// table; the generated C++ and the JIT evaluate the settings' expressions (constants and
// parameters, so only at run time) and both hand the values to fox_config(), so that a unit is
// configured the same way whichever path built it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "runtime/fox/unit.hpp"

namespace dyson::runtime::fox {

// A setting of a DND `fox` block; each enumerator is spelt as the setting is in DND.
enum class FoxSetting : std::uint8_t {
  n_a,         // association units (whole)
  weights,     // n_w (whole)
  t_max,       // the second-order eligibility's peak time, s
  tau,         // instead of t_max: a first-order eligibility's time constant, s
  alpha1,      // overshoot learning rate (default 0.01 alpha2)
  alpha2,      // eligibility learning rate
  beta,        // output limiting factor
  min,         // the output's lower limit
  max,         // and its upper limit
  seed,        // displacement permutations and hash (whole)
  gate_error,  // bool: the gate multiplies the error, not the eligibility's driving force
  gate_edge,   // bool: the gate acts at its rising edges
};

struct FoxSettingName {
  std::string_view name;  // as written in DND
  FoxSetting setting;
  bool boolean;  // a bool setting; the others are numbers
};

// Every setting, in the order docs/language.md lists them.
inline constexpr std::array<FoxSettingName, 12> fox_setting_names{{
    {"n_a", FoxSetting::n_a, false},
    {"weights", FoxSetting::weights, false},
    {"t_max", FoxSetting::t_max, false},
    {"tau", FoxSetting::tau, false},
    {"alpha1", FoxSetting::alpha1, false},
    {"alpha2", FoxSetting::alpha2, false},
    {"beta", FoxSetting::beta, false},
    {"min", FoxSetting::min, false},
    {"max", FoxSetting::max, false},
    {"seed", FoxSetting::seed, false},
    {"gate_error", FoxSetting::gate_error, true},
    {"gate_edge", FoxSetting::gate_edge, true},
}};

// The setting a DND name stands for; nullopt when a `fox` block has no such setting.
std::optional<FoxSetting> find_fox_setting(std::string_view name);
// Its DND name.
std::string_view fox_setting_name(FoxSetting setting);

// An input's `in [min, max] / resolution`, as evaluated.
struct FoxInputSetting {
  double min = 0.0;
  double max = 1.0;
  double resolution = 100.0;  // must be whole
};

// A setting's evaluated value; a bool setting is 0 or 1 (the JIT hands every value over as a
// double). Two constructors rather than one double, so that the generated code can list a bool
// expression ({FoxSetting::gate_edge, up}) without a narrowing cast.
struct FoxSettingValue {
  constexpr FoxSettingValue(FoxSetting s, double v) : setting(s), value(v) {}
  constexpr FoxSettingValue(FoxSetting s, bool v) : setting(s), value(v ? 1.0 : 0.0) {}
  FoxSetting setting;
  double value;
};

// The configuration of unit `unit` from its block: its inputs, the settings given (each at most
// once, in any order; the others keep FoxConfig's defaults), its control period `dt` and whether
// it has a `hold` clause. n_a, weights, seed and each resolution must be whole numbers that fit
// their types; `tau` selects the first-order eligibility, and t_max and tau exclude each other; a
// bool setting is true when its value is not 0. A value breaking these rules is refused with a
// RunError naming the unit and the setting; the unit's own constructor checks the rest (ranges,
// signs) when make_fox_unit() builds it.
FoxConfig fox_config(std::string_view unit, std::span<const FoxInputSetting> inputs,
                     std::span<const FoxSettingValue> settings, double dt, bool sample_and_hold);

}  // namespace dyson::runtime::fox
