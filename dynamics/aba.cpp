#include "dynamics/aba.hpp"

#include <Eigen/LU>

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
  auto& S = data.S;  // constant per joint, filled by Data's constructor
  auto& vel = data.v;
  auto& c = data.c;
  auto& acc = data.a;
  auto& IA = data.IA;
  auto& pA = data.pA;
  auto& U = data.U;
  auto& Dinv = data.Dinv;
  auto& u = data.u;
  auto& qdd = data.qdd;

  // Each per-body step is compiled for the joint's size NV (1, 3 or 6) with fixed-size blocks:
  // S_i = S[i].leftCols<NV>() is 6 x NV, D_i is NV x NV (a scalar for a hinge).

  // Pass 1, outward: joint transforms, velocities, velocity-product accelerations and rigid-body
  // bias forces (RBDA table 7.1, first loop).
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    const Joint& joint = body.joint;
    const int p = body.parent;
    Xup[i] = joint_transform(joint, q) * body.X_tree;
    with_fixed_nv(joint.nv, [&](auto NV) {
      const Motion vJ = S[i].leftCols<NV>() * v.segment<NV>(joint.v_index);
      if (p < 0) {
        vel[i] = vJ;
        c[i].setZero();  // cJ = 0 and the world does not move
      } else {
        vel[i] = Xup[i].apply_motion(vel[p]) + vJ;
        c[i] = cross_motion(vel[i], vJ);  // c = cJ + v x vJ with cJ = 0
      }
    });
    IA[i] = body.I;
    pA[i] = cross_force(vel[i], body.I * vel[i]) - data.f_ext[i];  // table 7.1
  }

  // Pass 2, inward: articulated-body inertias and bias forces (table 7.1, second loop).
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    with_fixed_nv(joint.nv, [&](auto NV) {
      using JointBlock = Eigen::Matrix<double, NV, NV>;
      const auto S_i = S[i].leftCols<NV>();
      auto U_i = U[i].leftCols<NV>();
      U_i.noalias() = IA[i] * S_i;                   // U = IA S
      const JointBlock D_i = S_i.transpose() * U_i;  // D = S^T U
      const JointBlock Dinv_i = D_i.inverse();       // closed form for NV <= 4, LU for 6
      const auto u_i = (tau.segment<NV>(joint.v_index) - S_i.transpose() * pA[i]).eval();
      data.D[i].topLeftCorner<NV, NV>() = D_i;
      Dinv[i].topLeftCorner<NV, NV>() = Dinv_i;
      u[i].head<NV>() = u_i;
      if (p >= 0) {
        // Ia = IA - U D^-1 U^T, pa = pA + Ia c + U D^-1 u (table 7.1),
        // expressed in the parent's coordinates and added to its IA and pA.
        const Eigen::Matrix<double, 6, NV> UDinv = U_i * Dinv_i;
        Matrix6d Ia = IA[i];
        Ia.noalias() -= UDinv * U_i.transpose();
        Force pa = pA[i];
        pa.noalias() += Ia * c[i];
        pa.noalias() += UDinv * u_i;
        IA[p] += Xup[i].transpose_transform_inertia(Ia);
        pA[p] += Xup[i].transpose_apply_force(pa);
      }
    });
  }

  // Pass 3, outward: accelerations (table 7.1, third loop). Gravity enters as a fictitious
  // upward acceleration of the world, a_0 = -a_g (RBDA sec. 5.3).
  const Motion a_world = make_motion(Eigen::Vector3d::Zero(), -model.gravity);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    const Motion a_prime = Xup[i].apply_motion(p < 0 ? a_world : acc[p]) + c[i];
    with_fixed_nv(joint.nv, [&](auto NV) {
      auto qdd_i = qdd.segment<NV>(joint.v_index);
      // qdd = D^-1 (u - U^T a')
      qdd_i.noalias() = Dinv[i].topLeftCorner<NV, NV>() *
                        (u[i].head<NV>() - U[i].leftCols<NV>().transpose() * a_prime);
      acc[i] = a_prime;
      acc[i].noalias() += S[i].leftCols<NV>() * qdd_i;
    });
  }
}

}  // namespace dyson::dynamics
