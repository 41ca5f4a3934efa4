#include "dynamics/step.hpp"

#include "dynamics/aba.hpp"
#include "dynamics/argument_check.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/kinematics.hpp"

namespace dyson::dynamics {

StepWorkspace::StepWorkspace(const MultibodySystem& system)
    : data(system.model),
      contact(system.contacts.make_output()),
      kinematics(system.model.nq, system.model.nv),
      tau(Eigen::VectorXd::Zero(system.model.nv)),
      x(Eigen::VectorXd::Zero(system.model.nq + system.model.nv)),
      x_stage(x),
      dx_sum(x),
      k(x) {}

MultibodyState make_state(const MultibodySystem& system, StepWorkspace& /*workspace*/) {
  MultibodyState state;
  state.q = neutral_configuration(system.model);
  state.v = Eigen::VectorXd::Zero(system.model.nv);
  state.contact = system.contacts.make_state();  // cleared: no anchors yet
  return state;
}

void reset_contacts(const MultibodySystem& system, StepWorkspace& workspace,
                    MultibodyState& state) {
  state.contact.clear();
  commit_contacts(system, workspace, state);
}

void update_kinematics(const MultibodySystem& system, StepWorkspace& workspace,
                       const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (workspace.kinematics.holds(q, v)) return;
  world_kinematics(system.model, workspace.data, q, v);  // checks the sizes of q and v
  system.contacts.locate(system.terrain, workspace.data, workspace.contact);
  workspace.kinematics.remember(q, v);
}

void commit_contacts(const MultibodySystem& system, StepWorkspace& workspace,
                     MultibodyState& state) {
  commit_contacts(system, workspace, state.q, state.v, state.contact);
}

void commit_contacts(const MultibodySystem& system, StepWorkspace& workspace,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, ContactState& contact) {
  // All bodies, not only the contact bodies: the next step's first evaluation is at this (q, v)
  // and reuses them.
  update_kinematics(system, workspace, q, v);
  system.contacts.update(workspace.contact, contact);
}

void accelerations(const MultibodySystem& system, StepWorkspace& workspace,
                   const ContactState& contact, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v,
                   const Eigen::Ref<const Eigen::VectorXd>& tau_actuator) {
  const Model& model = system.model;
  check_size("accelerations", "tau_actuator", tau_actuator.size(), model.nv);
  Data& data = workspace.data;
  update_kinematics(system, workspace, q, v);  // all that follows reads them
  system.contacts.forces(data, contact, workspace.contact);
  for (int i = 0; i < model.num_bodies(); ++i) data.f_ext[i] = workspace.contact.body_forces[i];
  workspace.tau = tau_actuator;
  add_joint_passive_forces(model, q, v, workspace.tau, system.joint_forces);
  aba_after_kinematics(model, data, v, workspace.tau);  // the kinematics above are reused
}

void rhs(const MultibodySystem& system, StepWorkspace& workspace, const ContactState& contact,
         const Eigen::Ref<const Eigen::VectorXd>& tau_actuator, double /*t*/, const double* x,
         double* dx) {
  const int nq = system.model.nq, nv = system.model.nv;
  const Eigen::Map<const Eigen::VectorXd> q(x, nq), v(x + nq, nv);
  Eigen::Map<Eigen::VectorXd> qdot(dx, nq), vdot(dx + nq, nv);
  accelerations(system, workspace, contact, q, v, tau_actuator);
  configuration_derivative(system.model, q, v, qdot);
  vdot = workspace.data.qdd;
}

void step(const MultibodySystem& system, StepWorkspace& workspace, MultibodyState& state,
          const Eigen::Ref<const Eigen::VectorXd>& tau_actuator, double dt, IntegratorKind method) {
  const Model& model = system.model;
  check_size("step", "q", state.q.size(), model.nq);
  check_size("step", "v", state.v.size(), model.nv);
  switch (method) {
    case IntegratorKind::semi_implicit_euler:
      accelerations(system, workspace, state.contact, state.q, state.v, tau_actuator);
      state.v.noalias() += dt * workspace.data.qdd;
      integrate_configuration(model, state.q, state.v, dt, state.q);
      break;
    case IntegratorKind::rk4: {
      // Hairer, Norsett & Wanner table 1.2: k1 at x, k2 at x + h/2 k1, k3 at x + h/2 k2,
      // k4 at x + h k3; x += h/6 (k1 + 2 k2 + 2 k3 + k4).
      auto& x = workspace.x;
      auto& stage = workspace.x_stage;
      auto& sum = workspace.dx_sum;
      auto& k = workspace.k;
      const ContactState& frozen = state.contact;
      x << state.q, state.v;
      rhs(system, workspace, frozen, tau_actuator, state.t, x.data(), k.data());
      sum = k;
      stage = x + (0.5 * dt) * k;
      rhs(system, workspace, frozen, tau_actuator, state.t + 0.5 * dt, stage.data(), k.data());
      sum += 2.0 * k;
      stage = x + (0.5 * dt) * k;
      rhs(system, workspace, frozen, tau_actuator, state.t + 0.5 * dt, stage.data(), k.data());
      sum += 2.0 * k;
      stage = x + dt * k;
      rhs(system, workspace, frozen, tau_actuator, state.t + dt, stage.data(), k.data());
      sum += k;
      x += (dt / 6.0) * sum;
      state.q = x.head(model.nq);
      state.v = x.tail(model.nv);
      normalize_configuration(model, state.q);
      break;
    }
  }
  state.t += dt;
  commit_contacts(system, workspace, state);
}

}  // namespace dyson::dynamics
