#include "runtime/fox/fox_settings.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "runtime/run_error.hpp"

namespace dyson::runtime::fox {
namespace {

const FoxInputSetting kInput{-1.0, 1.0, 100.0};

FoxConfig config_with(std::vector<FoxSettingValue> settings) {
  return fox_config("f1", std::span(&kInput, 1), settings, 0.01, false);
}

// The RunError fox_config() throws for these settings, or "" when it accepts them.
std::string refusal(std::vector<FoxInputSetting> inputs, std::vector<FoxSettingValue> settings) {
  try {
    fox_config("f1", inputs, settings, 0.01, false);
  } catch (const RunError& error) {
    return error.what();
  }
  return "";
}

// Each DND name stands for its setting, and back; any other name for none.
TEST(FoxSettings, NamesRoundTrip) {
  for (const FoxSettingName& s : fox_setting_names) {
    ASSERT_TRUE(find_fox_setting(s.name).has_value()) << s.name;
    EXPECT_EQ(*find_fox_setting(s.name), s.setting) << s.name;
    EXPECT_EQ(fox_setting_name(s.setting), s.name);
    EXPECT_EQ(static_cast<std::size_t>(s.setting), &s - fox_setting_names.data()) << s.name;
  }
  EXPECT_FALSE(find_fox_setting("alpha").has_value());
  EXPECT_FALSE(find_fox_setting("hold").has_value());  // a clause, not a setting
  EXPECT_TRUE(fox_setting_names[10].boolean && fox_setting_names[11].boolean);
  EXPECT_FALSE(fox_setting_names[0].boolean);
}

// No settings: FoxConfig's defaults, with the inputs, the period and hold as given.
TEST(FoxSettings, UnsetSettingsKeepTheDefaults) {
  const std::vector<FoxInputSetting> inputs{{-1.0, 1.0, 100.0}, {0.0, 2.0, 80.0}};
  const FoxConfig config = fox_config("f1", inputs, {}, 0.004, true);
  const FoxConfig defaults;
  ASSERT_EQ(config.inputs.size(), 2u);
  EXPECT_EQ(config.inputs[1].min, 0.0);
  EXPECT_EQ(config.inputs[1].max, 2.0);
  EXPECT_EQ(config.inputs[1].resolution, 80);
  EXPECT_EQ(config.dt, 0.004);
  EXPECT_TRUE(config.sample_and_hold);
  EXPECT_EQ(config.num_association_units, defaults.num_association_units);
  EXPECT_EQ(config.num_weights, defaults.num_weights);
  EXPECT_EQ(config.profile, EligibilityProfile::second_order);
  EXPECT_EQ(config.time_constant, defaults.time_constant);
  EXPECT_EQ(config.alpha2, defaults.alpha2);
  EXPECT_EQ(config.beta, defaults.beta);
  EXPECT_FALSE(config.alpha1.has_value());
  EXPECT_EQ(config.output_min, defaults.output_min);
  EXPECT_EQ(config.output_max, defaults.output_max);
  EXPECT_EQ(config.gating, FoxGating::eligibility);
  EXPECT_EQ(config.gate_trigger, FoxGateTrigger::level);
  EXPECT_EQ(config.seed, defaults.seed);
}

// Every setting of the table lands in its field (a setting added to the table without a case here
// fails the count check).
TEST(FoxSettings, EverySettingSetsItsField) {
  struct Case {
    FoxSettingValue value;
    std::function<bool(const FoxConfig&)> holds;
  };
  const std::vector<Case> cases{
      {{FoxSetting::n_a, 7.0}, [](const FoxConfig& c) { return c.num_association_units == 7; }},
      {{FoxSetting::weights, 4099.0}, [](const FoxConfig& c) { return c.num_weights == 4099; }},
      {{FoxSetting::t_max, 0.25},
       [](const FoxConfig& c) {
         return c.profile == EligibilityProfile::second_order && c.time_constant == 0.25;
       }},
      {{FoxSetting::tau, 0.3},
       [](const FoxConfig& c) {
         return c.profile == EligibilityProfile::first_order && c.time_constant == 0.3;
       }},
      {{FoxSetting::alpha1, 0.005}, [](const FoxConfig& c) { return c.alpha1 == 0.005; }},
      {{FoxSetting::alpha2, 0.02}, [](const FoxConfig& c) { return c.alpha2 == 0.02; }},
      {{FoxSetting::beta, 0.001}, [](const FoxConfig& c) { return c.beta == 0.001; }},
      {{FoxSetting::min, -0.75}, [](const FoxConfig& c) { return c.output_min == -0.75; }},
      {{FoxSetting::max, 1.5}, [](const FoxConfig& c) { return c.output_max == 1.5; }},
      {{FoxSetting::seed, 12345678901.0},
       [](const FoxConfig& c) { return c.seed == 12345678901u; }},
      {{FoxSetting::gate_error, true},
       [](const FoxConfig& c) { return c.gating == FoxGating::error; }},
      {{FoxSetting::gate_edge, true},
       [](const FoxConfig& c) { return c.gate_trigger == FoxGateTrigger::rising_edge; }},
  };
  ASSERT_EQ(cases.size(), fox_setting_names.size());
  for (const Case& c : cases) {
    const std::string_view name = fox_setting_name(c.value.setting);
    EXPECT_TRUE(c.holds(config_with({c.value}))) << name;
    EXPECT_FALSE(c.holds(FoxConfig{})) << name << ": the case's value is the default";
  }
}

// A bool setting is on for a value other than 0 (the JIT's doubles), off for 0 (false).
TEST(FoxSettings, BoolSettingsFollowTheirValue) {
  EXPECT_EQ(FoxSettingValue(FoxSetting::gate_edge, true).value, 1.0);
  EXPECT_EQ(FoxSettingValue(FoxSetting::gate_edge, false).value, 0.0);
  EXPECT_EQ(config_with({{FoxSetting::gate_error, 1.0}}).gating, FoxGating::error);
  EXPECT_EQ(config_with({{FoxSetting::gate_error, false}}).gating, FoxGating::eligibility);
  EXPECT_EQ(config_with({{FoxSetting::gate_edge, false}}).gate_trigger, FoxGateTrigger::level);
}

// What fox_config() makes, a unit accepts: the table 7.5 row of docs/language.md.
TEST(FoxSettings, TheConfigurationBuildsAUnit) {
  const std::vector<FoxInputSetting> inputs{{-1.0, 1.0, 100.0}, {-1.0, 1.0, 100.0}, {0, 1, 80.0}};
  const std::vector<FoxSettingValue> settings{{FoxSetting::n_a, 20.0},
                                              {FoxSetting::weights, 100000.0},
                                              {FoxSetting::t_max, 0.4},
                                              {FoxSetting::alpha2, 0.0005},
                                              {FoxSetting::beta, 0.0}};
  const auto unit = make_fox_unit("f1", fox_config("f1", inputs, settings, 0.001, false));
  EXPECT_EQ(unit->config().num_association_units, 20);
  EXPECT_EQ(unit->addressing().num_inputs(), 3u);
}

// n_a, weights, seed and the resolutions are whole numbers: a fraction is refused, not truncated,
// naming the unit and the setting.
TEST(FoxSettings, NonWholeCountsAreRefused) {
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::n_a, 20.5}}),
            "FOX unit 'f1': setting n_a = 20.5 is not a whole number");
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::weights, 1000.25}}),
            "FOX unit 'f1': setting weights = 1000.25 is not a whole number");
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::seed, 1.5}}),
            "FOX unit 'f1': setting seed = 1.5 is not a whole number");
  EXPECT_EQ(refusal({kInput, {0.0, 1.0, 80.5}}, {}),
            "FOX unit 'f1': input 2's resolution = 80.5 is not a whole number");
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::n_a, std::nan("")}}),
            "FOX unit 'f1': setting n_a = nan is not a whole number");
}

// A whole number its type cannot hold is refused too (a cast would be undefined).
TEST(FoxSettings, CountsOutOfRangeAreRefused) {
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::seed, -1.0}}),
            "FOX unit 'f1': setting seed = -1 is out of range (0 to 18446744073709551615)");
  EXPECT_NE(refusal({kInput}, {{FoxSetting::seed, std::ldexp(1.0, 64)}}), "");
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::seed, std::ldexp(1.0, 63)}}), "");
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::n_a, 3e9}}),
            "FOX unit 'f1': setting n_a = 3e+09 is out of range (-2147483648 to 2147483647)");
  EXPECT_NE(refusal({kInput}, {{FoxSetting::weights, -2.0}}), "");
  EXPECT_NE(refusal({{0.0, 1.0, std::ldexp(1.0, 31)}}, {}), "");
}

// Each setting once; t_max and tau name the same time constant and exclude each other.
TEST(FoxSettings, ConflictingSettingsAreRefused) {
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::alpha2, 0.1}, {FoxSetting::alpha2, 0.2}}),
            "FOX unit 'f1': setting alpha2 is given twice");
  const std::string both =
      "FOX unit 'f1': t_max (a second-order eligibility) and tau (a first-order one) are both "
      "given";
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::t_max, 0.4}, {FoxSetting::tau, 0.2}}), both);
  EXPECT_EQ(refusal({kInput}, {{FoxSetting::tau, 0.2}, {FoxSetting::t_max, 0.4}}), both);
}

}  // namespace
}  // namespace dyson::runtime::fox
