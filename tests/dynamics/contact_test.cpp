// Ground contact (figure 7.1): settling under the normal springs, stick and slip on an incline
// against Coulomb's law, no pulling, anchors set, dragged and cleared.
#include "dynamics/contact.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/kinematics.hpp"
#include "dynamics/step.hpp"
#include "dynamics/urdf_loader.hpp"

namespace dyson::dynamics {
namespace {

SpatialInertia point_inertia(double mass) {
  SpatialInertia inertia;
  inertia.mass = mass;
  return inertia;
}

// A point mass on three prismatic joints x, y, z (massless carriers), its contact point at the
// mass.
Model point_mass(double mass) {
  Model model;
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ()};
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    BodySpec spec;
    spec.body_name = std::string("carrier_") + names[i];
    spec.joint_name = names[i];
    spec.parent = i - 1;
    spec.type = JointType::prismatic;
    spec.axis = axes[i];
    spec.inertia = point_inertia(i == 2 ? mass : 0.0);
    add_body(model, spec);
  }
  model.contact_points.push_back({"mass", 2, Eigen::Vector3d::Zero()});
  return model;
}

// A floating box (half sizes a, b, c; COM at the body origin) with contact points at the four
// bottom corners.
Model floating_box(double mass, double a, double b, double c) {
  Model model;
  BodySpec spec;
  spec.body_name = "box";
  spec.joint_name = "base";
  spec.type = JointType::floating;
  spec.inertia.mass = mass;
  spec.inertia.inertia_com =
      Eigen::Vector3d(mass / 3.0 * (b * b + c * c), mass / 3.0 * (a * a + c * c),
                      mass / 3.0 * (a * a + b * b))
          .asDiagonal();
  add_body(model, spec);
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      model.contact_points.push_back({"corner", 0, Eigen::Vector3d(sx * a, sy * b, -c)});
    }
  }
  return model;
}

// A plane rising along +x at angle `slope` through the origin's neighbourhood (a long ramp).
Terrain incline(double slope, const ContactParameters& ground) {
  Terrain terrain;
  terrain.ground = ground;
  Ramp ramp;
  ramp.name = "incline";
  ramp.start = {-50.0, 0.0};
  ramp.width = 20.0;
  ramp.up_length = 100.0;
  ramp.top_length = 0.0;
  ramp.down_length = 0.0;
  ramp.rise = 100.0 * std::tan(slope);
  terrain.add_ramp(ramp);
  return terrain;
}

// A body resting on n contact points sinks m g / (n k_n): a floating 10 kg box on its 4 corners
// under table 7.1's constants, to 1e-6 relative after settling, level and at rest.
TEST(Contact, RestingBodySinksWeightOverSpringConstants) {
  const double mass = 10.0, c = 0.05;
  Model model = floating_box(mass, 0.2, 0.1, c);
  const Terrain terrain;  // table 7.1
  model.gravity = {0.0, 0.0, -terrain.gravity};
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.q[2] = c + 0.01;  // 1 cm above the ground
  reset_contacts(system, workspace, state);
  for (int k = 0; k < 3000; ++k) {
    step(system, workspace, state, Eigen::VectorXd::Zero(model.nv), 1e-3, IntegratorKind::rk4);
  }
  const double sink = mass * terrain.gravity / (4.0 * terrain.ground.normal_stiffness);
  EXPECT_NEAR(c - state.q[2], sink, 1e-6 * sink);
  EXPECT_NEAR(state.v.norm(), 0.0, 1e-9);
  EXPECT_NEAR(state.q.segment<4>(3).cwiseAbs().maxCoeff(), 1.0, 1e-12);  // still level
  double total = 0.0;
  for (const ContactOutput::Point& p : workspace.contact.points) {
    EXPECT_TRUE(p.in_contact);
    total += p.normal_force;
  }
  EXPECT_NEAR(total, mass * terrain.gravity, 1e-6 * mass * terrain.gravity);
}

// The block-on-an-incline experiment: a 1 kg point mass starting at rest in normal equilibrium on
// a plane of the given slope. k_p = 20000 N/m here (table 7.1 has k_p = 0, under which sticking
// is purely viscous and a loaded point creeps at F / d_p); mu_s, mu_k, k_n, d_n, d_p are
// table 7.1's.
struct InclineRun {
  std::vector<double> t, speed_down;  // speed along the slope, downhill positive
  double displacement_1s = 0.0, displacement_3s = 0.0;
  bool slid = false;
};

InclineRun run_incline(double slope, double duration, double planar_stiffness, bool preloaded) {
  ContactParameters ground;
  ground.planar_stiffness = planar_stiffness;
  const double mass = 1.0, g = 9.81;
  Model model = point_mass(mass);
  model.gravity = {0.0, 0.0, -g};
  const Terrain terrain = incline(slope, ground);
  const ContactModel contacts(model, ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  const Eigen::Vector3d n = terrain.normal(0.0, 0.0);
  const Eigen::Vector3d down = -Eigen::Vector3d(std::cos(slope), 0.0, std::sin(slope));
  const double depth = mass * g * std::cos(slope) / ground.normal_stiffness;
  const Eigen::Vector3d start = Eigen::Vector3d(0.0, 0.0, terrain.height(0.0, 0.0)) - depth * n;
  state.q = start;
  reset_contacts(system, workspace, state);
  if (preloaded)
    state.contact.points[0].anchor -= down * (mass * g * std::sin(slope) / planar_stiffness);
  InclineRun run;
  const double dt = 1e-4;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 1; k <= steps; ++k) {
    step(system, workspace, state, Eigen::Vector3d::Zero(), dt, IntegratorKind::rk4);
    run.slid = run.slid || state.contact.points[0].sliding;
    run.t.push_back(state.t);
    run.speed_down.push_back(state.v.dot(down));
    const double along = (state.q - start).dot(down);
    if (k == steps / 3) run.displacement_1s = along;
    if (k == steps) run.displacement_3s = along;
  }
  return run;
}

// At atan(mu_s) - 0.01 rad a resting block (spring preloaded, k_p = 20000 N/m) sticks: it does
// not move a micrometre in three seconds.
TEST(Contact, BlockSticksJustBelowTheFrictionAngle) {
  const double slope = std::atan(2.5) - 0.01;
  const InclineRun run = run_incline(slope, 3.0, 20000.0, true);
  EXPECT_FALSE(run.slid);
  EXPECT_LT(std::abs(run.displacement_1s), 1e-6);
  EXPECT_LT(std::abs(run.displacement_3s), 1e-6);
}

// Put down with a slack spring, the block's planar force overshoots the static load while the
// spring takes it up (the damper adds to the spring force as the block decelerates), by more than
// the 2.9% margin below atan(mu_s) at k_p = 20000 N/m (it slips), but by less with a softer,
// overdamped k_p = 1000 N/m: then it sticks, creeping m g sin a / k_p (9 mm) and no further
// (to 0.1 um after 3 s, the spring's time constant d_p / k_p being 0.25 s).
TEST(Contact, BlockPutDownSticksWhenThePlanarSpringIsOverdamped) {
  const double slope = std::atan(2.5) - 0.01;
  const double stretch = 9.81 * std::sin(slope) / 1000.0;
  const InclineRun run = run_incline(slope, 3.0, 1000.0, false);
  EXPECT_FALSE(run.slid);
  EXPECT_LT(run.displacement_1s, stretch);  // approached from below: overdamped, no overshoot
  EXPECT_NEAR(run.displacement_3s, stretch, 1e-7);
  EXPECT_TRUE(run_incline(slope, 0.2, 20000.0, false).slid);
}

// At atan(mu_s) + 0.01 rad it slips, and then accelerates as kinetic friction predicts,
// a = g (sin a - mu_k cos a), to 1%.
TEST(Contact, BlockSlidesJustAboveTheFrictionAngleWithKineticFriction) {
  const double slope = std::atan(2.5) + 0.01;
  const InclineRun run = run_incline(slope, 1.5, 20000.0, false);
  ASSERT_TRUE(run.slid);
  const std::size_t i0 = run.t.size() / 3, i1 = run.t.size() - 1;
  const double measured = (run.speed_down[i1] - run.speed_down[i0]) / (run.t[i1] - run.t[i0]);
  const double predicted = 9.81 * (std::sin(slope) - 1.8 * std::cos(slope));
  EXPECT_NEAR(measured, predicted, 0.01 * predicted);
  RecordProperty("slide_acceleration_relative_error", std::to_string(measured / predicted - 1.0));
}

// The normal force never pulls: a point just inside the ground moving out fast feels no force,
// and a dropped, bouncing mass sees N >= 0 throughout.
TEST(Contact, NormalForceNeverPulls) {
  Model model = point_mass(1.0);
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  Data data(model);
  ContactState state = contacts.make_state();
  ContactOutput out = contacts.make_output();
  forward_kinematics(model, data, Eigen::Vector3d(0.0, 0.0, -0.001),
                     Eigen::Vector3d(0.3, 0.0, 1.0));
  contacts.update(terrain, data, state);
  contacts.compute(terrain, data, state, out);
  EXPECT_TRUE(out.points[0].in_contact);
  EXPECT_EQ(out.points[0].normal_force, 0.0);         // k_n 0.001 - d_n 1.0 < 0, clamped
  EXPECT_EQ(out.points[0].planar_force.norm(), 0.0);  // limited by mu N = 0
  EXPECT_EQ(out.body_forces[2].norm(), 0.0);

  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState s = make_state(system, workspace);
  s.q << 0.0, 0.0, 0.2;
  s.v << 0.5, 0.0, 0.0;
  reset_contacts(system, workspace, s);
  double min_force = 0.0;
  int in_contact_steps = 0;
  for (int k = 0; k < 1000; ++k) {
    step(system, workspace, s, Eigen::Vector3d::Zero(), 1e-3, IntegratorKind::rk4);
    min_force = std::min(min_force, workspace.contact.points[0].normal_force);
    in_contact_steps += workspace.contact.points[0].in_contact;
  }
  EXPECT_GE(min_force, 0.0);
  EXPECT_GT(in_contact_steps, 100);
}

// Anchors: set at the point of first contact, kept while sticking, cleared on lift-off, set
// anew at the next touchdown.
TEST(Contact, AnchorsAreSetAtFirstContactAndResetOnLiftOff) {
  Model model = point_mass(1.0);
  Terrain terrain;
  terrain.ground.planar_stiffness = 1000.0;
  const ContactModel contacts(model, terrain.ground);
  Data data(model);
  ContactState state = contacts.make_state();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  forward_kinematics(model, data, Eigen::Vector3d(0.1, 0.2, 0.05), zero);
  contacts.update(terrain, data, state);
  EXPECT_FALSE(state.points[0].in_contact);
  forward_kinematics(model, data, Eigen::Vector3d(0.1, 0.2, -0.01), zero);
  contacts.update(terrain, data, state);
  ASSERT_TRUE(state.points[0].in_contact);
  EXPECT_EQ(state.points[0].anchor, Eigen::Vector3d(0.1, 0.2, 0.0));
  forward_kinematics(model, data, Eigen::Vector3d(0.1001, 0.2, -0.01), zero);  // small stretch
  contacts.update(terrain, data, state);
  EXPECT_FALSE(state.points[0].sliding);
  EXPECT_EQ(state.points[0].anchor, Eigen::Vector3d(0.1, 0.2, 0.0));
  forward_kinematics(model, data, Eigen::Vector3d(0.3, 0.2, 0.02), zero);  // lift-off
  contacts.update(terrain, data, state);
  EXPECT_FALSE(state.points[0].in_contact);
  EXPECT_FALSE(state.points[0].sliding);
  forward_kinematics(model, data, Eigen::Vector3d(0.5, -0.1, -0.002), zero);  // touchdown
  contacts.update(terrain, data, state);
  ASSERT_TRUE(state.points[0].in_contact);
  EXPECT_EQ(state.points[0].anchor, Eigen::Vector3d(0.5, -0.1, 0.0));
}

// Stick and slip: the planar force is limited by mu_s N while sticking; past it the point slips,
// the anchor is dragged to k_p |e| = mu_k N and the force is limited by mu_k N; it re-sticks when
// the trial force falls below mu_k N.
TEST(Contact, StickSlipLimitsAndAnchorDrag) {
  Model model = point_mass(1.0);
  Terrain terrain;
  ContactParameters& p = terrain.ground;
  p.planar_stiffness = 1000.0;
  p.planar_damping = 0.0;
  p.normal_damping = 0.0;
  p.static_friction = 1.0;
  p.kinetic_friction = 0.5;
  const ContactModel contacts(model, p);
  Data data(model);
  ContactState state = contacts.make_state();
  ContactOutput out = contacts.make_output();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const double depth = 0.001, N = p.normal_stiffness * depth;  // N = 10
  const auto at = [&](double x) {
    forward_kinematics(model, data, Eigen::Vector3d(x, 0.0, -depth), zero);
    contacts.compute(terrain, data, state, out);
  };
  at(0.0);
  contacts.update(terrain, data, state);  // anchor at x = 0
  at(0.005);                              // 5 N < mu_s N = 10: spring force
  EXPECT_NEAR(out.points[0].planar_force.x(), -5.0, 1e-12);
  EXPECT_NEAR(out.points[0].normal_force, N, 1e-12);
  at(0.02);  // 20 N > 10: limited to mu_s N within the step
  EXPECT_NEAR(out.points[0].planar_force.x(), -10.0, 1e-12);
  contacts.update(terrain, data, state);  // commit: slips, anchor dragged to 0.02 - 0.005
  EXPECT_TRUE(state.points[0].sliding);
  EXPECT_NEAR(state.points[0].anchor.x(), 0.015, 1e-15);
  at(0.03);  // sliding: limited to mu_k N = 5
  EXPECT_NEAR(out.points[0].planar_force.x(), -5.0, 1e-12);
  EXPECT_TRUE(out.points[0].sliding);
  at(0.018);  // back towards the anchor: 3 N < mu_k N: re-sticks at commit
  contacts.update(terrain, data, state);
  EXPECT_FALSE(state.points[0].sliding);
  EXPECT_NEAR(state.points[0].anchor.x(), 0.015, 1e-15);
}

// The contact force enters the dynamics: a point mass resting on the ground is held up exactly
// (its acceleration is zero at N = m g).
TEST(Contact, ForcesReachTheDynamicsThroughFext) {
  Model model = point_mass(2.0);
  const Terrain terrain;
  const ContactModel contacts(model, terrain.ground);
  const MultibodySystem system{model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState state = make_state(system, workspace);
  state.q << 0.3, -0.2, -2.0 * 9.81 / terrain.ground.normal_stiffness;
  reset_contacts(system, workspace, state);
  accelerations(system, workspace, state.contact, state.q, state.v, Eigen::Vector3d::Zero());
  EXPECT_NEAR(workspace.data.qdd.norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace dyson::dynamics
