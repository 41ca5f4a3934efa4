// Forward kinematics: body poses (world-from-body, oMi) and body spatial velocities.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// Fills data.Xup and data.oMi from q (size nq). (data.S is constant, set by Data's constructor.)
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
// Also fills data.v (body coordinates: v_i = Xup_i v_parent + S_i qd_i, RBDA table 5.1) from v
// (size nv).
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v);

// The same for the listed bodies only: `bodies` is in increasing order and holds every listed
// body's parent (a set closed under ancestors, such as ContactModel::kinematic_bodies()). The
// other bodies' Xup, oMi and v are left as they were. Allocates nothing.
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v, const std::vector<int>& bodies);

// World position of a point given in body coordinates. Needs forward_kinematics(q) first.
Eigen::Vector3d point_position(const Data& data, int body, const Eigen::Vector3d& point_in_body);
// World-frame linear velocity of a point fixed in a body. Needs forward_kinematics(q, v) first.
Eigen::Vector3d point_velocity(const Data& data, int body, const Eigen::Vector3d& point_in_body);

// The spatial force on `body`, in its coordinates at its origin (the form Data::f_ext takes), of a
// world-frame linear force `force_world` applied at the world point `point_world` (which moves with
// the body). Moment = (point - body origin) x force, rotated into body coordinates (RBDA sec. 2.9).
// Needs forward_kinematics(q) first (reads data.oMi). Add the result to data.f_ext[body].
Force world_force_at_point(const Data& data, int body, const Eigen::Vector3d& point_world,
                           const Eigen::Vector3d& force_world);
// The same for a point given in body coordinates (a contact point, say).
Force world_force_at_body_point(const Data& data, int body, const Eigen::Vector3d& point_in_body,
                                const Eigen::Vector3d& force_world);

}  // namespace dyson::dynamics
