#include "dynamics/kinematics.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

void forward_kinematics(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_size("forward_kinematics", "q", q.size(), model.nq);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const Body& body = model.bodies[i];
    data.Xup[i] = joint_transform(body.joint, q) * body.X_tree;
    const Pose parent_M_body = Pose::from_transform(data.Xup[i]);
    data.oMi[i] = body.parent < 0 ? parent_M_body : data.oMi[body.parent] * parent_M_body;
  }
}

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  check_size("forward_kinematics", "v", v.size(), model.nv);
  forward_kinematics(model, data, q);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const Joint& joint = model.bodies[i].joint;
    const Motion vJ = data.S[i] * v.segment(joint.v_index, joint.nv);
    const int parent = model.bodies[i].parent;
    data.v[i] = parent < 0 ? vJ : Motion(data.Xup[i].apply_motion(data.v[parent]) + vJ);
  }
}

Eigen::Vector3d point_position(const Data& data, int body, const Eigen::Vector3d& point_in_body) {
  return data.oMi[body].act(point_in_body);
}

Eigen::Vector3d point_velocity(const Data& data, int body, const Eigen::Vector3d& point_in_body) {
  // The spatial velocity's linear part is the velocity of the body-frame origin; shift it to the
  // point (v_p = v_o + w x p), then rotate into world coordinates.
  const Motion& v = data.v[body];
  const Eigen::Vector3d w = v.head<3>();
  return data.oMi[body].rotation * (v.tail<3>() + w.cross(point_in_body));
}

Force world_force_at_body_point(const Data& data, int body, const Eigen::Vector3d& point_in_body,
                                const Eigen::Vector3d& force_world) {
  const Eigen::Vector3d force_body = data.oMi[body].rotation.transpose() * force_world;
  Force f;
  f << point_in_body.cross(force_body), force_body;
  return f;
}

Force world_force_at_point(const Data& data, int body, const Eigen::Vector3d& point_world,
                           const Eigen::Vector3d& force_world) {
  const Pose& oMi = data.oMi[body];
  return world_force_at_body_point(
      data, body, oMi.rotation.transpose() * (point_world - oMi.translation), force_world);
}

}  // namespace dyson::dynamics
