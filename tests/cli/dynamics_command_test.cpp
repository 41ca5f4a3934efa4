// `dyson dynamics`' state files: what the command prints for a state, and its located errors for
// bad ones (the inputs tests/fuzz/dynamics_state_fuzz.cpp found are among them).
#include "cli/dynamics_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "dynamics/urdf_loader.hpp"

namespace dyson::cli {
namespace {

const dynamics::Model& hopper() {
  static const dynamics::Model model =
      dynamics::load_urdf_file(DYSON_SOURCE_DIR "/examples/hopper/hopper.urdf");
  return model;
}

// The DynamicsCommandError message for `state`, or "no error".
std::string state_error(const std::string& state, bool contacts = false) {
  try {
    dynamics_report(hopper(), "state.json", state, contacts);
  } catch (const DynamicsCommandError& e) {
    return e.what();
  }
  return "no error";
}

// Without a state file the model is at rest in its neutral configuration: qdd is finite.
TEST(DynamicsCommand, NeutralStateReportsFiniteAccelerations) {
  const auto result = nlohmann::json::parse(dynamics_report(hopper(), "", "", true));
  EXPECT_EQ(result.at("nq"), 12);
  ASSERT_EQ(result.at("qdd").size(), 10u);
  for (const auto& qdd : result.at("qdd")) EXPECT_TRUE(qdd.is_number()) << result.dump();
}

// Malformed and mis-sized states are refused with the file's name and what is wrong.
TEST(DynamicsCommand, BadStatesAreLocatedErrors) {
  EXPECT_EQ(state_error("{\"q\": [1,"),
            "state.json:1:9: error: malformed JSON: syntax error "
            "while parsing value - unexpected end of input; expected "
            "'[', '{', or a literal");
  EXPECT_EQ(state_error("{\"qd\": []}"),
            "state.json: error: unknown key 'qd' (expected q, v and tau)");
  EXPECT_EQ(state_error("{\"v\": [1, 2]}"),
            "state.json: error: 'v' has 2 entries, but model 'hopper' has nv = 10");
}

// A number beyond a double's range is a located error, not nlohmann's out_of_range escaping to
// the command's "dyson: error:" fallback (found by tests/fuzz/dynamics_state_fuzz.cpp).
TEST(DynamicsCommand, NumberBeyondADoubleIsAnError) {
  EXPECT_EQ(state_error("{\"v\": [1e400]}"),
            "state.json: error: malformed JSON: number overflow parsing '1e400'");
}

// A finite state so large that the accelerations overflow is refused, not printed as null
// (found by tests/fuzz/dynamics_state_fuzz.cpp), with and without contacts.
TEST(DynamicsCommand, StateWhoseAccelerationsOverflowIsAnError) {
  const std::string huge = R"({"v": [1e300, 1e300, 1e300, 1e300, 1e300, 1e300, 1e300, 1e300,
                                     1e300, 1e300]})";
  for (const bool contacts : {false, true}) {
    EXPECT_EQ(state_error(huge, contacts),
              "state.json: error: the accelerations at this state are not finite (a number in q, "
              "v or tau is too large)");
  }
}

}  // namespace
}  // namespace dyson::cli
