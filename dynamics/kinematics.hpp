// Forward kinematics: body poses (world-from-body, oMi) and body spatial velocities.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// Fills data.oMi from q (size nq).
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
// Also fills, from v (size nv), data.v (body coordinates, RBDA table 5.1's v_i) and the world-
// coordinate data.oS (each joint's motion subspace oX_i S_i) and data.ov (v_i at the world
// origin, ov_i = ov_parent + oS_i qd_i), which aba_after_kinematics() reuses.
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v);

// forward_kinematics(q, v) without the body-coordinate data.v: oMi, oS and ov only, which is all
// that aba_after_kinematics(), point_velocity() and the contact forces read (the step's path).
void world_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v);

// data.v (body coordinates) from the oMi and ov that world_kinematics() left: what
// forward_kinematics(q, v) adds to it, bit for bit.
void body_velocities(const Model& model, Data& data);
// World position of a point given in body coordinates. Needs forward_kinematics(q) first.
inline Eigen::Vector3d point_position(const Data& data, int body,
                                      const Eigen::Vector3d& point_in_body) {
  return data.oMi[body].act(point_in_body);
}
// World-frame linear velocity of a point fixed in a body. Needs forward_kinematics(q, v) or
// world_kinematics(q, v) first.
inline Eigen::Vector3d point_velocity(const Data& data, int body,
                                      const Eigen::Vector3d& point_in_body) {
  // ov's linear part is the velocity of the body point at the world origin; shift it to the
  // point's world position x (v_x = v_O + w x x).
  const Motion& ov = data.ov[body];
  const Eigen::Vector3d w = ov.head<3>();
  return ov.tail<3>() + w.cross(point_position(data, body, point_in_body));
}

// The spatial force on `body`, in its coordinates at its origin (the form Data::f_ext takes), of a
// world-frame linear force `force_world` applied at the world point `point_world` (which moves with
// the body). Moment = (point - body origin) x force, rotated into body coordinates (RBDA sec. 2.9).
// Needs forward_kinematics(q) first (reads data.oMi). Add the result to data.f_ext[body].
Force world_force_at_point(const Data& data, int body, const Eigen::Vector3d& point_world,
                           const Eigen::Vector3d& force_world);
// The same for a point given in body coordinates (a contact point, say).
inline Force world_force_at_body_point(const Data& data, int body,
                                       const Eigen::Vector3d& point_in_body,
                                       const Eigen::Vector3d& force_world) {
  const Eigen::Vector3d force_body = data.oMi[body].rotation.transpose() * force_world;
  Force f;
  f << point_in_body.cross(force_body), force_body;
  return f;
}

}  // namespace dyson::dynamics
