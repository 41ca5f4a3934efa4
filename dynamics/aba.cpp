#include "dynamics/aba.hpp"

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {

void aba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
         const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  check_size("aba", "q", q.size(), model.nq);
  check_size("aba", "v", v.size(), model.nv);
  check_size("aba", "tau", tau.size(), model.nv);
  const int n = model.num_bodies();
  // The book's names for Data's workspace, so the loops read like table 7.1.
  auto& Xup = data.Xup;
  auto& S = data.S;
  auto& vel = data.v;
  auto& c = data.c;
  auto& acc = data.a;
  auto& IA = data.IA;
  auto& pA = data.pA;
  auto& U = data.U;
  auto& D = data.D;
  auto& Dinv = data.Dinv;
  auto& u = data.u;
  auto& qdd = data.qdd;

  // Pass 1, outward: joint transforms, velocities, velocity-product accelerations and rigid-body
  // bias forces (RBDA table 7.1, first loop).
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    const Joint& joint = body.joint;
    const int p = body.parent;
    Xup[i] = joint_transform(joint, q) * body.X_tree;
    motion_subspace(joint, q, S[i]);
    const Motion vJ = S[i] * v.segment(joint.v_index, joint.nv);
    if (p < 0) {
      vel[i] = vJ;
      c[i].setZero();  // cJ = 0 and the world does not move
    } else {
      vel[i] = Xup[i].apply_motion(vel[p]) + vJ;
      c[i] = cross_motion(vel[i], vJ);  // c = cJ + v x vJ with cJ = 0
    }
    IA[i] = body.I;
    pA[i] = cross_force(vel[i], body.I * vel[i]);  // pA = v x* I v (no external forces yet)
  }

  // Pass 2, inward: articulated-body inertias and bias forces (table 7.1, second loop).
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    // lazyProduct: these blocks have at most 6 columns, too small for Eigen's GEMM dispatch.
    U[i].noalias() = IA[i].lazyProduct(S[i]);
    D[i].noalias() = S[i].transpose().lazyProduct(U[i]);
    u[i] = tau.segment(joint.v_index, joint.nv);
    u[i].noalias() -= S[i].transpose().lazyProduct(pA[i]);
    invert_joint_inertia(D[i], Dinv[i]);
    if (p >= 0) {
      // Ia = IA - U D^-1 U^T, pa = pA + Ia c + U D^-1 u (table 7.1),
      // expressed in the parent's coordinates and added to its IA and pA.
      const JointSubspace UDinv = U[i].lazyProduct(Dinv[i]);
      Matrix6d Ia = IA[i];
      Ia.noalias() -= UDinv.lazyProduct(U[i].transpose());
      Force pa = pA[i];
      pa.noalias() += Ia * c[i];
      pa.noalias() += UDinv.lazyProduct(u[i]);
      IA[p] += Xup[i].transpose_transform_inertia(Ia);
      pA[p] += Xup[i].transpose_apply_force(pa);
    }
  }

  // Pass 3, outward: accelerations (table 7.1, third loop). Gravity enters as a fictitious
  // upward acceleration of the world, a_0 = -a_g (RBDA sec. 5.3).
  const Motion a_world = make_motion(Eigen::Vector3d::Zero(), -model.gravity);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    const Motion a_prime = Xup[i].apply_motion(p < 0 ? a_world : acc[p]) + c[i];
    auto qdd_i = qdd.segment(joint.v_index, joint.nv);
    JointVector rhs = u[i];
    rhs.noalias() -= U[i].transpose().lazyProduct(a_prime);
    qdd_i.noalias() = Dinv[i].lazyProduct(rhs);  // qdd = D^-1 (u - U^T a')
    acc[i] = a_prime;
    acc[i].noalias() += S[i].lazyProduct(qdd_i);
  }
}

}  // namespace dyson::dynamics
