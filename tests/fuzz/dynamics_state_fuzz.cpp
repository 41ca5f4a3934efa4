// Fuzz target: any bytes as the --state file of `dyson dynamics`, through dynamics_report() (what
// run_dynamics_command() prints once it has read the files) on the example biped (a floating
// base and 18 hinges) and hopper (a floating base, a ball joint and a slider), each loaded once,
// with and without --contacts. A bad state must be refused with the command's own located
// DynamicsCommandError; a crash, any other exception (the command would print it only through
// its "dyson: error: " fallback, which hides a bug), or a state accepted whose printed
// accelerations are not finite (JSON null: nonsense printed instead of an error) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cli/dynamics_command.hpp"
#include "dynamics/model.hpp"
#include "dynamics/urdf_loader.hpp"

namespace {

dyson::dynamics::Model example(const char* name) {
  return dyson::dynamics::load_urdf_file(std::string(DYSON_SOURCE_DIR) + "/examples/" + name + "/" +
                                         name + ".urdf");
}

void report(const dyson::dynamics::Model& model, std::string_view state, bool contacts) {
  std::string output;
  try {
    output = dyson::cli::dynamics_report(model, "state.json", state, contacts);
  } catch (const dyson::cli::DynamicsCommandError&) {
    return;
  }
  const nlohmann::json result = nlohmann::json::parse(output);
  for (const auto& qdd : result.at("qdd")) {
    if (!qdd.is_number()) {
      std::fprintf(stderr, "dynamics_state_fuzz: non-finite accelerations printed\n%s\n",
                   output.c_str());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dyson::dynamics::Model biped = example("biped"), hopper = example("hopper");
  const std::string_view state(reinterpret_cast<const char*>(data), size);
  for (const dyson::dynamics::Model* model : {&biped, &hopper}) {
    report(*model, state, false);
    report(*model, state, true);
  }
  return 0;
}
