#include "dynamics/kinematics.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

void forward_kinematics(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_size("forward_kinematics", "q", q.size(), model.nq);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const Body& body = model.bodies[i];
    data.Xup[i] = joint_transform(body.joint, q, body.X_tree);
    const Pose parent_M_body = Pose::from_transform(data.Xup[i]);
    data.oMi[i] = body.parent < 0 ? parent_M_body : data.oMi[body.parent] * parent_M_body;
  }
}

namespace {

// Body i's Xup, oMi and v from its parent's (RBDA table 5.1's outward pass).
void body_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, int i) {
  const Body& body = model.bodies[i];
  const Joint& joint = body.joint;
  const int parent = body.parent;
  data.Xup[i] = joint_transform(joint, q, body.X_tree);
  const Pose parent_M_body = Pose::from_transform(data.Xup[i]);
  data.oMi[i] = parent < 0 ? parent_M_body : data.oMi[parent] * parent_M_body;
  with_fixed_nv(joint.nv, [&](auto NV) {  // fixed-size S qd (a dynamic product is slow here)
    const Motion vJ = data.S[i].leftCols<NV>() * v.segment<NV>(joint.v_index);
    data.v[i] = parent < 0 ? vJ : Motion(data.Xup[i].apply_motion(data.v[parent]) + vJ);
  });
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  check_size("forward_kinematics", "q", q.size(), model.nq);
  check_size("forward_kinematics", "v", v.size(), model.nv);
  for (int i = 0; i < model.num_bodies(); ++i) body_kinematics(model, data, q, v, i);
}

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v,
                        const std::vector<int>& bodies) {
  check_size("forward_kinematics", "q", q.size(), model.nq);
  check_size("forward_kinematics", "v", v.size(), model.nv);
  for (const int i : bodies) body_kinematics(model, data, q, v, i);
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
