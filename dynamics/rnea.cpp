#include "dynamics/rnea.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

void rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& v,
          const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  check_size("rnea", "q", q.size(), model.nq);
  check_size("rnea", "v", v.size(), model.nv);
  check_size("rnea", "qdd", qdd.size(), model.nv);
  const int n = model.num_bodies();
  // Gravity as an upward acceleration of the world, a_0 = -a_g (RBDA sec. 5.3).
  const Motion a_world = make_motion(Eigen::Vector3d::Zero(), -model.gravity);

  // Outward pass: velocities, accelerations, and the net force each body needs (table 5.1).
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    const Joint& joint = body.joint;
    const int p = body.parent;
    data.Xup[i] = joint_transform(joint, q, body.X_tree);
    const Motion vJ = data.S[i] * v.segment(joint.v_index, joint.nv);
    const Motion aJ = data.S[i] * qdd.segment(joint.v_index, joint.nv);
    if (p < 0) {
      data.v[i] = vJ;
      data.a[i] = data.Xup[i].apply_motion(a_world) + aJ;
    } else {
      data.v[i] = data.Xup[i].apply_motion(data.v[p]) + vJ;
      data.a[i] = data.Xup[i].apply_motion(data.a[p]) + aJ + cross_motion(data.v[i], vJ);
    }
    // f = I a + v x* I v - f_ext (table 5.1; f_ext is already in body coordinates)
    data.f[i] = body.I * data.a[i] + cross_force(data.v[i], body.I * data.v[i]) - data.f_ext[i];
  }

  // Inward pass: project onto the joint (tau = S^T f) and pass the rest to the parent.
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    data.tau.segment(joint.v_index, joint.nv).noalias() = data.S[i].transpose() * data.f[i];
    if (p >= 0) data.f[p] += data.Xup[i].transpose_apply_force(data.f[i]);
  }
}

}  // namespace dyson::dynamics
