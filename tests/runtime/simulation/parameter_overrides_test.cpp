#include "runtime/simulation/parameter_overrides.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "runtime/run_error.hpp"

namespace dyson::runtime::simulation {
namespace {

std::string error_of(const std::vector<std::string>& assignments) {
  try {
    ParameterOverrides overrides(assignments);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

// An override replaces the default; parameters without one keep it; all requests are recorded.
TEST(ParameterOverrides, OverrideReplacesDefaultAndRequestsAreRecorded) {
  ParameterOverrides overrides(std::vector<std::string>{"gain=2.5", "pid.kp=-1e-3"});
  EXPECT_EQ(overrides.real("gain", 1.0), 2.5);
  EXPECT_EQ(overrides.real("offset", 0.25), 0.25);
  EXPECT_EQ(overrides.real("pid.kp", 3.0), -1e-3);
  EXPECT_EQ(overrides.real("gain", 1.0), 2.5);  // asked twice, recorded once
  EXPECT_NO_THROW(overrides.check_all_used());
  ASSERT_EQ(overrides.parameters().size(), 3u);
  EXPECT_EQ(overrides.parameters()[0].name, "gain");
  EXPECT_EQ(overrides.parameters()[0].default_value, 1.0);
  EXPECT_EQ(overrides.parameters()[0].value, 2.5);
  EXPECT_EQ(overrides.parameters()[1].name, "offset");
  EXPECT_EQ(overrides.parameters()[1].value, 0.25);
}

// Malformed assignments are RunErrors that quote the text and say what is wrong with it.
TEST(ParameterOverrides, MalformedAssignmentsAreErrors) {
  EXPECT_NE(error_of({"gain"}).find("'gain': expected NAME=VALUE"), std::string::npos);
  EXPECT_NE(error_of({"=1"}).find("name is empty"), std::string::npos);
  for (const char* bad : {"gain=", "gain=abc", "gain=1x", "gain=nan", "gain=inf", "gain=1e999"}) {
    EXPECT_NE(error_of({bad}).find("is not a finite number"), std::string::npos) << bad;
  }
  EXPECT_NE(error_of({"gain=1", "gain=2"}).find("'gain' is set twice"), std::string::npos);
  EXPECT_NE(error_of({"x==1"}).find("the value '=1' is not a finite number"), std::string::npos);
  EXPECT_EQ(error_of({"gain=+1", "a.b=1e-3", "c=-0"}), "");
}

// An override naming no parameter is an error that suggests the nearest known names.
TEST(ParameterOverrides, UnknownNameSuggestsNearestNames) {
  ParameterOverrides overrides(std::vector<std::string>{"gian=2", "kp=1", "zzzzzz=0"});
  overrides.real("gain", 1.0);
  overrides.real("pid.kp", 1.0);
  try {
    overrides.check_all_used();
    FAIL() << "no error";
  } catch (const RunError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("unknown parameter 'gian'; did you mean 'gain'?"), std::string::npos)
        << message;
    EXPECT_NE(message.find("unknown parameter 'kp'; did you mean 'pid.kp'?"), std::string::npos)
        << message;
    EXPECT_NE(message.find("unknown parameter 'zzzzzz' (--list-parameters"), std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace dyson::runtime::simulation
