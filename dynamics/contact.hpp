// Ground contact (thesis figure 7.1, section 7.4; McMillan's DynaMechs penalty model).
//
// Each contact point is a point fixed in a body. While it is inside the terrain it feels
//  * a normal spring-damper along the surface normal n: N = k_n depth - d_n (n . v), clamped at
//    zero so that the ground only pushes (N >= 0), and
//  * a planar spring-damper between the anchor (the point of first contact, on the surface) and
//    the point, in the tangent plane: F_trial = -k_p e_t - d_p v_t, where e_t is the tangential
//    part of (point - anchor) and v_t the tangential velocity,
//  * limited by Coulomb friction: |F_t| <= mu N, with mu = mu_s while sticking and mu_k while
//    sliding; beyond the limit F_t = F_trial mu N / |F_trial|.
// Stick and slip (DynaMechs):
//  * sticking, |F_trial| > mu_s N          -> sliding;
//  * sliding, |F_trial| < mu_k N           -> sticking (this also catches a reversal of the slip
//    velocity: the damping term then opposes the dragged spring, so |F_trial| drops below mu_k N);
//  * while sliding the anchor is dragged after the point so that the spring alone carries
//    k_p |e_t| = mu_k N (with k_p = 0 the anchor follows the point's projection);
//  * leaving the terrain clears the anchor.
//
// The anchors and stick/slip flags are a discrete ContactState that changes only at step
// boundaries (update(), after each accepted step), so that forces within one step (RK4 stages, or
// a CVODE right-hand side) are a continuous function of (q, v) given the committed state. A point
// that enters the terrain mid-step has no committed anchor yet: its current surface projection
// stands in for it (so e_t = 0 until the step is committed), and it sticks (mu = mu_s).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/contact_parameters.hpp"
#include "dynamics/data.hpp"
#include "dynamics/model.hpp"
#include "dynamics/terrain.hpp"

namespace dyson::dynamics {

// The discrete contact state, one entry per contact point (see the file comment).
struct ContactState {
  struct Point {
    bool in_contact = false;  // an anchor is set
    bool sliding = false;
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // world, on the surface
  };
  std::vector<Point> points;
  // Clears every anchor (all points out of contact).
  void clear();
};

// What one force evaluation found (sensors: "contact state and forces"), and the forces it
// applies to the bodies.
struct ContactOutput {
  struct Point {
    // Where the point is (ContactModel::locate(): a function of the kinematics alone).
    bool in_contact = false;  // inside the terrain now
    double depth = 0.0;       // m, > 0 inside
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d position = Eigen::Vector3d::Zero();       // world
    Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();  // its projection on the surface
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();       // world; zero when not inside
    // The forces on it (ContactModel::forces(): also a function of the committed state).
    bool sliding = false;       // committed state is sliding (and the point is in contact)
    double normal_force = 0.0;  // N >= 0
    Eigen::Vector3d planar_force = Eigen::Vector3d::Zero();  // world, in the tangent plane
  };
  std::vector<Point> points;
  AlignedVector<Force> body_forces;  // f_ext per body: the spatial force ON the body, body coords
};

class ContactModel {
 public:
  // The model's own contact points (Model::contact_points, from the URDF extension).
  ContactModel(const Model& model, const ContactParameters& parameters);
  // Explicit points (ContactPoint: name, body index, point in body coordinates). Throws
  // std::invalid_argument for a body index out of range, negative constants or mu_k > mu_s.
  ContactModel(const Model& model, std::vector<ContactPoint> points,
               const ContactParameters& parameters);

  int num_points() const { return static_cast<int>(points_.size()); }
  const std::vector<ContactPoint>& points() const { return points_; }
  const ContactParameters& parameters() const { return parameters_; }

  // A cleared state and an output sized for this model (allocation happens here only).
  ContactState make_state() const;
  ContactOutput make_output() const;

  // Contact forces at the current kinematics under the committed state: locate(), then
  // forces(). Needs forward_kinematics(q, v) or world_kinematics(q, v). Fills every entry of
  // `output`; output.body_forces is what goes into Data::f_ext. Allocates nothing.
  void compute(const Terrain& terrain, const Data& data, const ContactState& state,
               ContactOutput& output) const;
  // The two halves of compute(), so that a caller holding the located points of the current
  // kinematics (the step's commit did it at the same q, v) skips the first:
  //  * locate(): each point's position, terrain depth, normal, surface point and velocity;
  //  * forces(): from those and the committed state, the forces and output.body_forces (reads
  //    data.oMi to turn them into body forces).
  void locate(const Terrain& terrain, const Data& data, ContactOutput& output) const;
  void forces(const Data& data, const ContactState& state, ContactOutput& output) const;
  // Commits a step: sets, drags and clears anchors and switches stick/slip from the points
  // located at the step's end (locate() there). From a cleared state it initialises the anchors
  // of the points already inside. Allocates nothing.
  void update(const ContactOutput& located, ContactState& state) const;
  // The same, locating the points itself (needs forward_kinematics(q, v) at the step's end).
  void update(const Terrain& terrain, const Data& data, ContactState& state) const;

 private:
  int num_bodies_ = 0;
  std::vector<ContactPoint> points_;
  ContactParameters parameters_;
};

}  // namespace dyson::dynamics
