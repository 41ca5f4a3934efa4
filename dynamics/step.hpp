// One fixed simulation step of a robot on the terrain: kinematics, contact forces (contact.hpp),
// passive joint efforts (joint_forces.hpp), ABA, integration, and the commit of the contact state.
//
// The system (Model, Terrain, ContactModel) is const; everything that changes is in a
// MultibodyState (q, v, the discrete ContactState, t) and a StepWorkspace (Data and all scratch),
// both sized once, so step() allocates nothing (Drake's System/Context split).
//
// The continuous part is the ODE x' = f(x) over x = [q | v] (nq + nv values) with the actuator
// efforts and the ContactState frozen: rhs() evaluates it in the form CVODE's CVRhsFn needs, so an
// adaptive solver can drive the same dynamics between commits (call commit_contacts() at the
// accepted output times).
#pragma once

#include <Eigen/Core>

#include "dynamics/contact.hpp"
#include "dynamics/data.hpp"
#include "dynamics/joint_forces.hpp"
#include "dynamics/kinematics_cache.hpp"
#include "dynamics/model.hpp"
#include "dynamics/terrain.hpp"

namespace dyson::dynamics {

enum class IntegratorKind {
  semi_implicit_euler,  // v += dt qdd(q, v); q = integrate_configuration(q, v_new, dt). Order 1.
  rk4,                  // classic RK4 on [q | v], then normalize_configuration(q). Order 4.
};

// The const parts of a simulated robot and its environment (all referenced, none owned).
struct MultibodySystem {
  const Model& model;
  const Terrain& terrain;
  const ContactModel& contacts;
  JointForceOptions joint_forces;
};

struct MultibodyState {
  Eigen::VectorXd q;  // nq
  Eigen::VectorXd v;  // nv
  ContactState contact;
  double t = 0.0;
};

// All scratch of a step; after step() (or accelerations()), `contact` and `data` describe the last
// evaluation and `tau` holds the total joint effort (actuators + passive), except that step()'s
// commit leaves the end state's kinematics and located contact points in them. The kinematics
// are world_kinematics()' (oMi, oS, ov): the body-coordinate data.v is not computed on this path
// (call body_velocities() or forward_kinematics(q, v) for it).
//
// `kinematics` says at which (q, v) data's world kinematics and contact.points' locations are:
// accelerations() and commit_contacts() skip both when it holds their (q, v), so a step costs one
// kinematics pass, not two. Whoever writes `data`'s kinematics otherwise must call
// kinematics.forget() (or compute them with update_kinematics()).
struct StepWorkspace {
  explicit StepWorkspace(const MultibodySystem& system);
  Data data;
  ContactOutput contact;
  KinematicsCache kinematics;
  Eigen::VectorXd tau;                    // nv
  Eigen::VectorXd x, x_stage, dx_sum, k;  // nq + nv: RK4's state, stage and sums
};

// World kinematics (oMi, oS, ov) and the contact points located at (q, v), into workspace.data
// and workspace.contact, unless workspace.kinematics holds them already. Checks the sizes.
void update_kinematics(const MultibodySystem& system, StepWorkspace& workspace,
                       const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v);

// q neutral, v zero, t = 0, and a cleared contact state (no anchors): set q and v, then
// commit_contacts() (from a cleared state it anchors the points already inside).
MultibodyState make_state(const MultibodySystem& system, StepWorkspace& workspace);

// Commits the contact state at (state.q, state.v) as the end of a step (step() does this itself):
// anchors kept, set, dragged or cleared. Leaves the kinematics at (q, v) in the workspace (see
// update_kinematics()) for the next step's first evaluation. Allocates nothing.
void commit_contacts(const MultibodySystem& system, StepWorkspace& workspace,
                     MultibodyState& state);
// The same for a contact state and (q, v) held elsewhere (the runtime's plant).
void commit_contacts(const MultibodySystem& system, StepWorkspace& workspace,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, ContactState& contact);
// After setting q, v by hand (a jump, not a step): clears the contact state, then anchors the
// points already inside where they are (sticking). Allocates nothing.
void reset_contacts(const MultibodySystem& system, StepWorkspace& workspace, MultibodyState& state);

// qdd at (q, v) under `tau_actuator` (nv) with `contact` frozen, into workspace.data.qdd; fills
// workspace.contact and workspace.tau. Sizes checked (std::invalid_argument). Allocates nothing.
void accelerations(const MultibodySystem& system, StepWorkspace& workspace,
                   const ContactState& contact, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v,
                   const Eigen::Ref<const Eigen::VectorXd>& tau_actuator);

// x' = f(x): x = [q | v], dx = [configuration_derivative(q, v) | qdd], nq + nv values each (the
// shape of CVODE's right-hand side; t is unused, the system is autonomous while tau is held).
void rhs(const MultibodySystem& system, StepWorkspace& workspace, const ContactState& contact,
         const Eigen::Ref<const Eigen::VectorXd>& tau_actuator, double t, const double* x,
         double* dx);

// Advances state by dt with tau_actuator held, then commits the contact state. Allocates nothing.
void step(const MultibodySystem& system, StepWorkspace& workspace, MultibodyState& state,
          const Eigen::Ref<const Eigen::VectorXd>& tau_actuator, double dt, IntegratorKind method);

}  // namespace dyson::dynamics
