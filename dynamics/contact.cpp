#include "dynamics/contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "dynamics/kinematics.hpp"

namespace dyson::dynamics {
namespace {

// Where one point is: position and surface; its velocity only when it is inside (the forces need
// it then, and most points of a walking robot are in the air).
void locate_point(const Terrain& terrain, const Data& data, const ContactPoint& spec,
                  ContactOutput::Point& out) {
  out.position = point_position(data, spec.body, spec.point);
  const SurfaceContact surface = terrain.contact(out.position);
  out.depth = surface.depth;
  out.normal = surface.normal;
  out.surface_point = surface.surface_point;
  out.in_contact = surface.depth > 0.0;
  out.velocity =
      out.in_contact ? point_velocity(data, spec.body, spec.point) : Eigen::Vector3d::Zero();
}

// The spring-damper forces of one point inside the terrain against `anchor`, before the friction
// limit.
struct SpringDampers {
  double normal_force = 0.0;  // N, clamped at zero
  Eigen::Vector3d stretch;    // e_t, tangential (point - anchor)
  Eigen::Vector3d trial;      // -k_p e_t - d_p v_t
};

SpringDampers spring_dampers(const ContactParameters& p, const Eigen::Vector3d& anchor,
                             const ContactOutput::Point& at) {
  SpringDampers f;
  const Eigen::Vector3d& n = at.normal;
  const double normal_velocity = n.dot(at.velocity);
  f.normal_force =
      std::max(0.0, p.normal_stiffness * at.depth - p.normal_damping * normal_velocity);
  const Eigen::Vector3d offset = at.position - anchor;
  f.stretch = offset - n * n.dot(offset);
  const Eigen::Vector3d planar_velocity = at.velocity - n * normal_velocity;
  f.trial = -p.planar_stiffness * f.stretch - p.planar_damping * planar_velocity;
  return f;
}

// The commit of one located point: anchors set, dragged or cleared, stick/slip switched.
void commit_point(const ContactParameters& p, const ContactOutput::Point& at,
                  ContactState::Point& s) {
  if (!at.in_contact) {
    s = ContactState::Point{};  // lift-off clears the anchor
    return;
  }
  if (!s.in_contact) {  // first contact: anchor at the point's projection on the surface
    s.in_contact = true;
    s.sliding = false;
    s.anchor = at.surface_point;
  }
  const SpringDampers f = spring_dampers(p, s.anchor, at);
  const double trial = f.trial.norm();
  if (!s.sliding && trial > p.static_friction * f.normal_force)
    s.sliding = true;
  else if (s.sliding && trial < p.kinetic_friction * f.normal_force)
    s.sliding = false;
  if (s.sliding) {
    // Drag the anchor so that the spring alone carries the kinetic limit, k_p |e_t| = mu_k N.
    const double limit = p.kinetic_friction * f.normal_force;
    const double stretch = f.stretch.norm();
    if (p.planar_stiffness <= 0.0) {
      s.anchor = at.surface_point;
    } else if (p.planar_stiffness * stretch > limit) {
      s.anchor = at.surface_point - f.stretch * (limit / (p.planar_stiffness * stretch));
    }
  }
}

}  // namespace

void ContactState::clear() {
  for (Point& point : points) point = Point{};
}

ContactModel::ContactModel(const Model& model, const ContactParameters& parameters)
    : ContactModel(model, model.contact_points, parameters) {}

ContactModel::ContactModel(const Model& model, std::vector<ContactPoint> points,
                           const ContactParameters& parameters)
    : num_bodies_(model.num_bodies()), points_(std::move(points)), parameters_(parameters) {
  for (const ContactPoint& point : points_) {
    if (point.body < 0 || point.body >= num_bodies_) {
      throw std::invalid_argument("contact point '" + point.name + "': body index " +
                                  std::to_string(point.body) + " out of range");
    }
  }
  const ContactParameters& p = parameters_;
  if (!(p.normal_stiffness >= 0.0 && p.normal_damping >= 0.0 && p.planar_stiffness >= 0.0 &&
        p.planar_damping >= 0.0 && p.kinetic_friction >= 0.0 &&
        p.kinetic_friction <= p.static_friction)) {
    throw std::invalid_argument(
        "contact parameters: constants must be non-negative and mu_k <= mu_s");
  }
}

ContactState ContactModel::make_state() const {
  ContactState state;
  state.points.resize(points_.size());
  return state;
}

ContactOutput ContactModel::make_output() const {
  ContactOutput output;
  output.points.resize(points_.size());
  output.body_forces.assign(static_cast<std::size_t>(num_bodies_), Force::Zero());
  return output;
}

void ContactModel::compute(const Terrain& terrain, const Data& data, const ContactState& state,
                           ContactOutput& output) const {
  locate(terrain, data, output);
  forces(data, state, output);
}

void ContactModel::locate(const Terrain& terrain, const Data& data, ContactOutput& output) const {
  for (std::size_t i = 0; i < points_.size(); ++i)
    locate_point(terrain, data, points_[i], output.points[i]);
}

void ContactModel::forces(const Data& data, const ContactState& state,
                          ContactOutput& output) const {
  for (Force& f : output.body_forces) f.setZero();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const ContactPoint& spec = points_[i];
    const ContactState::Point& committed = state.points[i];
    ContactOutput::Point& out = output.points[i];
    if (!out.in_contact) {
      out.sliding = false;
      out.normal_force = 0.0;
      out.planar_force.setZero();
      continue;
    }
    // A point that entered the terrain within this step has no committed anchor: its surface
    // projection stands in (see the header).
    const bool anchored = committed.in_contact;
    const SpringDampers f =
        spring_dampers(parameters_, anchored ? committed.anchor : out.surface_point, out);
    const bool sliding = anchored && committed.sliding;
    const double limit =
        (sliding ? parameters_.kinetic_friction : parameters_.static_friction) * f.normal_force;
    const double trial = f.trial.norm();
    out.sliding = sliding;
    out.normal_force = f.normal_force;
    out.planar_force = trial > limit ? Eigen::Vector3d(f.trial * (limit / trial)) : f.trial;
    const Eigen::Vector3d force = f.normal_force * out.normal + out.planar_force;
    output.body_forces[spec.body] += world_force_at_body_point(data, spec.body, spec.point, force);
  }
}

void ContactModel::update(const ContactOutput& located, ContactState& state) const {
  for (std::size_t i = 0; i < points_.size(); ++i)
    commit_point(parameters_, located.points[i], state.points[i]);
}

void ContactModel::update(const Terrain& terrain, const Data& data, ContactState& state) const {
  for (std::size_t i = 0; i < points_.size(); ++i) {
    ContactOutput::Point at;
    locate_point(terrain, data, points_[i], at);
    commit_point(parameters_, at, state.points[i]);
  }
}

}  // namespace dyson::dynamics
