// Fuzz target: any bytes as a URDF with Dyson's extension, through what `dyson build` and the
// simulators do with one: parse_urdf_extension() and load_urdf(). A bad model must come out as a
// ModelError (what the compiler and the simulators report as the user's error). A model that
// loads must also simulate: ABA at its neutral configuration at rest, and one step on the ground
// plane, must give finite accelerations and a finite state, since the loader promises to refuse
// models that cannot (non-finite numbers, no inertia along a joint). Anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <Eigen/Core>

#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/contact.hpp"
#include "dynamics/data.hpp"
#include "dynamics/model_error.hpp"
#include "dynamics/step.hpp"
#include "dynamics/terrain.hpp"
#include "dynamics/urdf_extension.hpp"
#include "dynamics/urdf_loader.hpp"

namespace {

namespace dyn = dyson::dynamics;

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "urdf_fuzz: a model that loads %s\n", what);
  std::abort();
}

void simulate(const dyn::Model& model) {
  const Eigen::VectorXd q = dyn::neutral_configuration(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
  dyn::Data data(model);
  dyn::aba(model, data, q, zero, zero);
  if (!data.qdd.allFinite()) finding("has non-finite accelerations at rest (ABA)");

  const dyn::Terrain terrain;
  const dyn::ContactModel contacts(model, terrain.ground);
  const dyn::MultibodySystem system{model, terrain, contacts, {}};
  dyn::StepWorkspace workspace(system);
  dyn::MultibodyState state = dyn::make_state(system, workspace);
  dyn::step(system, workspace, state, zero, 1e-3, dyn::IntegratorKind::semi_implicit_euler);
  if (!state.q.allFinite() || !state.v.allFinite()) finding("has a non-finite state after a step");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)dyn::parse_urdf_extension(text, "input.urdf");
  } catch (const dyn::ModelError&) {
  }
  try {
    simulate(dyn::load_urdf(text, "input.urdf"));
  } catch (const dyn::ModelError&) {
  }
  return 0;
}
