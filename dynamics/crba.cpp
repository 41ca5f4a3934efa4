#include "dynamics/crba.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

void crba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_size("crba", "q", q.size(), model.nq);
  const int n = model.num_bodies();
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    data.Xup[i] = joint_transform(body.joint, q, body.X_tree);  // S is constant (Data)
    data.Ic[i] = body.I;
  }

  // Table 6.2: visit bodies leaf-first, so that Ic_i is complete when body i is reached.
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint_i = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    auto& F = data.F[i];
    F.noalias() = data.Ic[i] * data.S[i];  // F = Ic S
    data.M.block(joint_i.v_index, joint_i.v_index, joint_i.nv, joint_i.nv).noalias() =
        data.S[i].transpose() * F;  // H_ii = S^T F
    // Walk F up to the root: H_ij = F^T S_j for every ancestor j.
    for (int j = i; model.bodies[j].parent >= 0;) {
      for (int k = 0; k < joint_i.nv; ++k) F.col(k) = data.Xup[j].transpose_apply_force(F.col(k));
      j = model.bodies[j].parent;
      const Joint& joint_j = model.bodies[j].joint;
      auto H_ij = data.M.block(joint_i.v_index, joint_j.v_index, joint_i.nv, joint_j.nv);
      H_ij.noalias() = F.transpose() * data.S[j];
      data.M.block(joint_j.v_index, joint_i.v_index, joint_j.nv, joint_i.nv) = H_ij.transpose();
    }
    if (p >= 0) data.Ic[p] += data.Xup[i].transpose_transform_inertia(data.Ic[i]);
  }
}

}  // namespace dyson::dynamics
