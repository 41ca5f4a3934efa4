// Forward kinematics: body poses (world-from-body, oMi) and body spatial velocities.
#pragma once

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// Fills data.Xup, data.S and data.oMi from q (size nq).
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
// Also fills data.v (body coordinates: v_i = Xup_i v_parent + S_i qd_i, RBDA table 5.1) from v
// (size nv).
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v);

// World position of a point given in body coordinates. Needs forward_kinematics(q) first.
Eigen::Vector3d point_position(const Data& data, int body, const Eigen::Vector3d& point_in_body);
// World-frame linear velocity of a point fixed in a body. Needs forward_kinematics(q, v) first.
Eigen::Vector3d point_velocity(const Data& data, int body, const Eigen::Vector3d& point_in_body);

}  // namespace dyson::dynamics
