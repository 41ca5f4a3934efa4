#include "dynamics/aba.hpp"

#include <cmath>

#include <Eigen/LU>

#include "dynamics/argument_check.hpp"

namespace dyson::dynamics {
namespace {

// D^{-1} for ABA's joint-space inertia D = S^T IA S (symmetric positive definite for a valid
// model). 1 and 3 DOF use Eigen's closed forms; for 6 (a floating base) Eigen's inverse() runs its
// blocked LU, so this inverts a Cholesky factor D = L L^T in fixed-size loops: D^-1 = L^-T L^-1.
template <int N>
Eigen::Matrix<double, N, N> inverse_joint_inertia(const Eigen::Matrix<double, N, N>& D) {
  if constexpr (N <= 4) {
    return D.inverse();
  } else {
    Eigen::Matrix<double, N, N> L = Eigen::Matrix<double, N, N>::Zero();
    for (int j = 0; j < N; ++j) {
      double d = D(j, j);
      for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
      L(j, j) = std::sqrt(d);
      for (int i = j + 1; i < N; ++i) {
        double s = D(i, j);
        for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
        L(i, j) = s / L(j, j);
      }
    }
    Eigen::Matrix<double, N, N> Linv = Eigen::Matrix<double, N, N>::Zero();  // lower triangular
    for (int j = 0; j < N; ++j) {
      Linv(j, j) = 1.0 / L(j, j);
      for (int i = j + 1; i < N; ++i) {
        double s = 0.0;
        for (int k = j; k < i; ++k) s -= L(i, k) * Linv(k, j);
        Linv(i, j) = s / L(i, i);
      }
    }
    return Linv.transpose() * Linv;
  }
}

// The three loops of RBDA table 7.1. With q == nullptr the joint transforms and body velocities
// are taken from data.Xup and data.v (forward_kinematics(q, v) already ran at this state).
void articulated_body_passes(const Model& model, Data& data,
                             const Eigen::Ref<const Eigen::VectorXd>* q,
                             const Eigen::Ref<const Eigen::VectorXd>& v,
                             const Eigen::Ref<const Eigen::VectorXd>& tau) {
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
  // S_i = S[i].leftCols<NV>() is 6 x NV, D_i is NV x NV (a scalar for a hinge). Where S_i is a
  // block of the identity from row k = data.S_offset[i] (data.hpp), S_i x is x placed at rows
  // k.., S_i^T y is y.segment<NV>(k) and IA S_i is IA.middleCols<NV>(k): no multiplication by S.

  // Pass 1, outward: joint transforms, velocities, velocity-product accelerations and rigid-body
  // bias forces (RBDA table 7.1, first loop).
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    const Joint& joint = body.joint;
    const int p = body.parent;
    const int k = data.S_offset[i];
    with_fixed_nv(joint.nv, [&](auto NV) {
      const auto qd_i = v.segment<NV>(joint.v_index);
      Motion vJ = Motion::Zero();
      if (k >= 0)
        vJ.segment<NV>(k) = qd_i;
      else
        vJ.noalias() = S[i].leftCols<NV>() * qd_i;
      if (q) {
        Xup[i] = joint_transform(joint, *q, body.X_tree);
        vel[i] = p < 0 ? vJ : Motion(Xup[i].apply_motion(vel[p]) + vJ);
      }
      if (p < 0)
        c[i].setZero();  // cJ = 0 and the world does not move
      else
        c[i] = cross_motion(vel[i], vJ);  // c = cJ + v x vJ with cJ = 0
    });
    IA[i] = body.I;
    pA[i] = cross_force(vel[i], body.I * vel[i]) - data.f_ext[i];  // table 7.1
  }

  // Pass 2, inward: articulated-body inertias and bias forces (table 7.1, second loop).
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    const int k = data.S_offset[i];
    with_fixed_nv(joint.nv, [&](auto NV) {
      using JointBlock = Eigen::Matrix<double, NV, NV>;
      auto U_i = U[i].leftCols<NV>();
      JointBlock D_i;
      Eigen::Matrix<double, NV, 1> u_i = tau.segment<NV>(joint.v_index);
      if (k >= 0) {
        U_i = IA[i].middleCols<NV>(k);         // U = IA S
        D_i = U_i.template middleRows<NV>(k);  // D = S^T U
        u_i -= pA[i].segment<NV>(k);           // u = tau - S^T pA
      } else {
        const auto S_i = S[i].leftCols<NV>();
        U_i.noalias() = IA[i] * S_i;
        D_i.noalias() = S_i.transpose() * U_i;
        u_i.noalias() -= S_i.transpose() * pA[i];
      }
      const JointBlock Dinv_i = inverse_joint_inertia<NV>(D_i);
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
    const int k = data.S_offset[i];
    acc[i] = Xup[i].apply_motion(p < 0 ? a_world : acc[p]) + c[i];  // a' = Xup a_p + c
    with_fixed_nv(joint.nv, [&](auto NV) {
      auto qdd_i = qdd.segment<NV>(joint.v_index);
      // qdd = D^-1 (u - U^T a'), a = a' + S qdd
      qdd_i.noalias() = Dinv[i].topLeftCorner<NV, NV>() *
                        (u[i].head<NV>() - U[i].leftCols<NV>().transpose() * acc[i]);
      if (k >= 0)
        acc[i].segment<NV>(k) += qdd_i;
      else
        acc[i].noalias() += S[i].leftCols<NV>() * qdd_i;
    });
  }
}

}  // namespace

void aba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
         const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  check_size("aba", "q", q.size(), model.nq);
  check_size("aba", "v", v.size(), model.nv);
  check_size("aba", "tau", tau.size(), model.nv);
  articulated_body_passes(model, data, &q, v, tau);
}

void aba_after_kinematics(const Model& model, Data& data,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Ref<const Eigen::VectorXd>& tau) {
  check_size("aba_after_kinematics", "v", v.size(), model.nv);
  check_size("aba_after_kinematics", "tau", tau.size(), model.nv);
  articulated_body_passes(model, data, nullptr, v, tau);
}

}  // namespace dyson::dynamics
