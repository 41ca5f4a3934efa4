#include "dynamics/kinematics.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {
namespace {

// v_i in body coordinates from ov_i: [R^T w; R^T (v_O + w x p)] (the velocity of the body point
// at the world origin, v_O, shifted to the body origin p).
void body_velocity(Data& data, int i) {
  const Pose& oMi = data.oMi[i];
  const Motion& ov = data.ov[i];
  const Eigen::Vector3d w = ov.head<3>();
  data.v[i] << oMi.rotation.transpose() * w,
      oMi.rotation.transpose() * (ov.tail<3>() + w.cross(oMi.translation));
}

// One body's step of the outward pass from its parent's entries (the world's for a root): oMi.
void body_pose(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q, int i) {
  const Body& body = model.bodies[i];
  const SpatialTransform& X_tree = body.X_tree;  // jointframe_X_parent
  Pose& oMi = data.oMi[i];
  // The joint frame in the world, oMp * (X_tree as a pose), then the joint's motion. X_tree is a
  // pure translation for most joints (a URDF origin without rpy): then R stays oMp's.
  if (body.parent < 0) {
    oMi = Pose::from_transform(X_tree);
  } else {
    const Pose& oMp = data.oMi[body.parent];
    oMi.translation = oMp.rotation * X_tree.r + oMp.translation;
    if (X_tree.E == Eigen::Matrix3d::Identity())
      oMi.rotation = oMp.rotation;
    else
      oMi.rotation.noalias() = oMp.rotation * X_tree.E.transpose();
  }
  apply_joint_motion(body.joint, q, oMi);
}

// The same for oS and ov (after body_pose).
void body_world_velocity(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                         int i) {
  const Joint& joint = model.bodies[i].joint;
  const int parent = model.bodies[i].parent;
  // oS = oX_i S_i with oX_i = [R 0; px R R] (R and p from oMi, RBDA sec. 2.8), column by column.
  // Where S_i is a block of the identity from row k (Data::S_offset: a hinge or slider along a
  // coordinate axis, a ball joint, a floating base), column j is a column of oX_i: [R e_k;
  // p x R e_k] for an angular row, [0; R e_(k-3)] for a linear one, with no multiplication by S.
  // vJ = oS qd is summed from the 3-vectors as they are formed (reading oS back at once would
  // stall on the stores); NV is fixed so that the loop unrolls.
  const Eigen::Matrix3d& R = data.oMi[i].rotation;
  const Eigen::Vector3d& p = data.oMi[i].translation;
  const int k = data.S_offset[i];
  with_fixed_nv(joint.nv, [&](auto NV) {
    Eigen::Vector3d vJ_angular = Eigen::Vector3d::Zero(), vJ_linear = Eigen::Vector3d::Zero();
    for (int j = 0; j < NV; ++j) {
      Eigen::Vector3d angular, linear;
      if (k < 0) {
        angular.noalias() = R * data.S[i].col(j).head<3>();
        linear.noalias() = R * data.S[i].col(j).tail<3>();
        linear += p.cross(angular);
      } else if (k + j < 3) {
        angular = R.col(k + j);
        linear = p.cross(angular);
      } else {
        angular.setZero();
        linear = R.col(k + j - 3);
      }
      data.oS[i].col(j) << angular, linear;
      const double qd = v[joint.v_index + j];
      vJ_angular += qd * angular;
      vJ_linear += qd * linear;
    }
    if (parent >= 0) {  // ov_i = ov_parent + vJ (RBDA table 5.1 in world coordinates)
      vJ_angular += data.ov[parent].head<3>();
      vJ_linear += data.ov[parent].tail<3>();
    }
    data.ov[i] << vJ_angular, vJ_linear;
  });
}

}  // namespace

void forward_kinematics(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_size("forward_kinematics", "q", q.size(), model.nq);
  for (int i = 0; i < model.num_bodies(); ++i) body_pose(model, data, q, i);
}

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  check_size("forward_kinematics", "q", q.size(), model.nq);
  check_size("forward_kinematics", "v", v.size(), model.nv);
  for (int i = 0; i < model.num_bodies(); ++i) {
    body_pose(model, data, q, i);
    body_world_velocity(model, data, v, i);
    body_velocity(data, i);
  }
}

void body_velocities(const Model& model, Data& data) {
  for (int i = 0; i < model.num_bodies(); ++i) body_velocity(data, i);
}

void world_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v) {
  check_size("world_kinematics", "q", q.size(), model.nq);
  check_size("world_kinematics", "v", v.size(), model.nv);
  for (int i = 0; i < model.num_bodies(); ++i) {
    body_pose(model, data, q, i);
    body_world_velocity(model, data, v, i);
  }
}

Force world_force_at_point(const Data& data, int body, const Eigen::Vector3d& point_world,
                           const Eigen::Vector3d& force_world) {
  const Pose& oMi = data.oMi[body];
  return world_force_at_body_point(
      data, body, oMi.rotation.transpose() * (point_world - oMi.translation), force_world);
}

}  // namespace dyson::dynamics
