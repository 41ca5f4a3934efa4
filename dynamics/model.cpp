#include "dynamics/model.hpp"

#include <stdexcept>

namespace dyson::dynamics {

int Model::find_joint(std::string_view joint_name) const {
  for (std::size_t i = 0; i < joint_names.size(); ++i)
    if (joint_names[i] == joint_name) return static_cast<int>(i);
  return -1;
}

int Model::find_body(std::string_view body_name) const {
  for (std::size_t i = 0; i < body_names.size(); ++i)
    if (body_names[i] == body_name) return static_cast<int>(i);
  return -1;
}

int add_body(Model& model, const BodySpec& spec) {
  const int index = model.num_bodies();
  if (spec.parent < -1 || spec.parent >= index)
    throw std::invalid_argument("add_body: body '" + spec.body_name +
                                "': parent must be -1 or an earlier body");
  const bool one_dof = joint_nv(spec.type) == 1;
  const double axis_norm = spec.axis.norm();
  if (one_dof && !(axis_norm > 1e-12))
    throw std::invalid_argument("add_body: joint '" + spec.joint_name + "': zero axis");
  if (!one_dof && spec.limit.enabled())
    throw std::invalid_argument("add_body: joint '" + spec.joint_name +
                                "': limits apply to 1-DOF joints only");

  Body body;
  body.name = spec.body_name;
  body.parent = spec.parent;
  body.joint.type = spec.type;
  body.joint.axis = one_dof ? Eigen::Vector3d(spec.axis / axis_norm) : Eigen::Vector3d::Zero();
  body.joint.q_index = model.nq;
  body.joint.v_index = model.nv;
  body.joint.nq = joint_nq(spec.type);
  body.joint.nv = joint_nv(spec.type);
  body.joint.limit = spec.limit;
  body.joint.friction = spec.friction;
  body.X_tree = spec.X_tree;
  body.inertia = spec.inertia;
  body.I = spec.inertia.matrix();

  model.joint_names.push_back(spec.joint_name);
  model.joint_q_index.push_back(body.joint.q_index);
  model.joint_v_index.push_back(body.joint.v_index);
  model.body_names.push_back(spec.body_name);

  const int nv_old = model.nv;
  model.nq += body.joint.nq;
  model.nv += body.joint.nv;
  model.joint_damping.conservativeResize(model.nv);
  model.joint_friction.conservativeResize(model.nv);
  model.joint_damping.segment(nv_old, body.joint.nv).setConstant(spec.friction.viscous);
  model.joint_friction.segment(nv_old, body.joint.nv).setConstant(spec.friction.coulomb);

  model.bodies.push_back(std::move(body));
  return index;
}

}  // namespace dyson::dynamics
