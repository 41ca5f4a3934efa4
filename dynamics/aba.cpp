#include "dynamics/aba.hpp"

#include <cmath>

#include <Eigen/LU>

#include "dynamics/argument_check.hpp"
#include "dynamics/kinematics.hpp"

namespace dyson::dynamics {
namespace {

// The Cholesky factor A = L L^T of a symmetric positive definite N x N matrix, in fixed-size
// loops (Eigen's LLT and inverse() run dynamic loops at these sizes, several times slower),
// with 1 / L(j, j) kept so that each diagonal entry is divided by once (a division costs a
// dozen products).
template <int N>
struct Cholesky {
  explicit Cholesky(const Eigen::Matrix<double, N, N>& A) {
    L.setZero();
    for (int j = 0; j < N; ++j) {
      double d = A(j, j);
      for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
      L(j, j) = std::sqrt(d);
      inverse_diagonal[j] = 1.0 / L(j, j);
      for (int i = j + 1; i < N; ++i) {
        double s = A(i, j);
        for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
        L(i, j) = s * inverse_diagonal[j];
      }
    }
  }
  // A^-1 = L^-T L^-1.
  Eigen::Matrix<double, N, N> inverse() const {
    Eigen::Matrix<double, N, N> Linv = Eigen::Matrix<double, N, N>::Zero();  // lower triangular
    for (int j = 0; j < N; ++j) {
      Linv(j, j) = inverse_diagonal[j];
      for (int i = j + 1; i < N; ++i) {
        double s = 0.0;
        for (int k = j; k < i; ++k) s -= L(i, k) * Linv(k, j);
        Linv(i, j) = s * inverse_diagonal[i];
      }
    }
    return Linv.transpose() * Linv;
  }
  // A^-1 b: L y = b forward, then L^T x = y backward.
  Eigen::Matrix<double, N, 1> solve(const Eigen::Matrix<double, N, 1>& b) const {
    Eigen::Matrix<double, N, 1> x;
    for (int i = 0; i < N; ++i) {
      double s = b[i];
      for (int k = 0; k < i; ++k) s -= L(i, k) * x[k];
      x[i] = s * inverse_diagonal[i];
    }
    for (int i = N - 1; i >= 0; --i) {
      double s = x[i];
      for (int k = i + 1; k < N; ++k) s -= L(k, i) * x[k];
      x[i] = s * inverse_diagonal[i];
    }
    return x;
  }
  Eigen::Matrix<double, N, N> L;
  Eigen::Matrix<double, N, 1> inverse_diagonal;
};

// D^{-1} for ABA's joint-space inertia D = S^T IA S (symmetric positive definite for a valid
// model): Eigen's closed forms for 1 and 3 DOF, the Cholesky factor's for 6.
template <int N>
Eigen::Matrix<double, N, N> inverse_joint_inertia(const Eigen::Matrix<double, N, N>& D) {
  if constexpr (N <= 4) {
    return D.inverse();
  } else {
    return Cholesky<N>(D).inverse();
  }
}

// A floating base at the root of the tree: ABA solves its 6 x 6 articulated inertia directly.
bool is_floating_root(const Model& model, int i) {
  return model.bodies[i].parent < 0 && model.bodies[i].joint.type == JointType::floating;
}

// Body i's rigid inertia in world coordinates: the COM c = R c_i + p and I_c = R I_c,i R^T (R and
// p from oMi); ten numbers where X^T I X would change 36.
SpatialInertia world_inertia(const SpatialInertia& body, const Pose& oMi) {
  const Eigen::Matrix3d& R = oMi.rotation;
  SpatialInertia world{body.mass, oMi.act(body.com), Eigen::Matrix3d()};
  Eigen::Matrix3d RI;
  RI.noalias() = R * body.inertia_com;
  world.inertia_com.noalias() = RI * R.transpose();
  return world;
}

// Its 6x6 matrix at the world origin (RBDA eq. 2.63, with m cx cx^T = m (|c|^2 1 - c c^T)).
void inertia_matrix(const SpatialInertia& I, Matrix6d& out) {
  const Eigen::Vector3d mc = I.mass * I.com;
  auto I_O = out.topLeftCorner<3, 3>();
  I_O.noalias() = I.inertia_com - mc * I.com.transpose();
  I_O.diagonal().array() += mc.dot(I.com);
  out.topRightCorner<3, 3>() << 0.0, -mc.z(), mc.y(), mc.z(), 0.0, -mc.x(), -mc.y(), mc.x(), 0.0;
  out.bottomLeftCorner<3, 3>() = out.topRightCorner<3, 3>().transpose();
  out.bottomRightCorner<3, 3>() = I.mass * Eigen::Matrix3d::Identity();
}

// The momentum I v from the ten numbers (not from the matrix just stored, which would stall):
// linear m (v_O + w x c), angular I_c w + c x linear.
Force momentum(const SpatialInertia& I, const Motion& v) {
  const Eigen::Vector3d w = v.head<3>();
  const Eigen::Vector3d linear = I.mass * (v.tail<3>() + w.cross(I.com));
  return make_motion(I.inertia_com * w + I.com.cross(linear), linear);
}

// The three loops of RBDA table 7.1, on the poses, world motion subspaces and velocities that
// world_kinematics(q, v) left in data.
//
// Every spatial quantity is in world coordinates at the world origin (as in Pinocchio's aba,
// WORLD convention), not in body coordinates as in table 7.1. The book's body coordinates need
// a congruence X^T Ia X (about 200 multiplications) to hand each articulated inertia to the
// parent; in one frame for all bodies it is added as it is. Each body instead turns its rigid
// inertia into the world (R I_c R^T and its COM) and its S (oX_i S_i, kinematics.cpp), and,
// since S_i moves with body i, c = v_i x vJ is the same expression in world coordinates
// (d(oS)/dt = v_i x oS).
void articulated_body_passes(const Model& model, Data& data,
                             const Eigen::Ref<const Eigen::VectorXd>& v,
                             const Eigen::Ref<const Eigen::VectorXd>& tau) {
  const int n = model.num_bodies();
  // The book's names for Data's workspace, so the loops read like table 7.1.
  auto& S = data.oS;
  auto& vel = data.ov;
  auto& c = data.oc;
  auto& acc = data.oa;
  auto& IA = data.oIA;
  auto& pA = data.opA;
  auto& U = data.oU;
  auto& Dinv = data.Dinv;
  auto& u = data.u;
  auto& qdd = data.qdd;

  // Each per-body step is compiled for the joint's size NV (1, 3 or 6) with fixed-size blocks:
  // S_i = S[i].leftCols<NV>() is 6 x NV, D_i is NV x NV (a scalar for a hinge).

  // Pass 1, outward: velocity-product accelerations, rigid-body inertias and bias forces (RBDA
  // table 7.1, first loop; Xup, S and v came from world_kinematics).
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    const Joint& joint = body.joint;
    const int p = body.parent;
    const Pose& oMi = data.oMi[i];
    with_fixed_nv(joint.nv, [&](auto NV) {
      const Motion vJ = S[i].leftCols<NV>() * v.segment<NV>(joint.v_index);
      if (p < 0)
        c[i].setZero();  // cJ = 0 and the world does not move
      else
        c[i] = cross_motion(vel[i], vJ);  // c = cJ + v x vJ with cJ = 0
    });
    const SpatialInertia I_i = world_inertia(body.inertia, oMi);
    inertia_matrix(I_i, IA[i]);
    pA[i] = cross_force(vel[i], momentum(I_i, vel[i]));  // pA = v x* I v - f_ext (table 7.1)
    const Force& f_ext = data.f_ext[i];
    if (!(f_ext.array() == 0.0).all()) pA[i] -= oMi.act_force(f_ext);  // most bodies have none
  }

  // Pass 2, inward: articulated-body inertias and bias forces (table 7.1, second loop).
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    if (is_floating_root(model, i)) continue;  // solved directly in pass 3
    with_fixed_nv(joint.nv, [&](auto NV) {
      using JointBlock = Eigen::Matrix<double, NV, NV>;
      const auto S_i = S[i].leftCols<NV>();
      auto U_i = U[i].leftCols<NV>();
      U_i.noalias() = IA[i] * S_i;                   // U = IA S
      const JointBlock D_i = S_i.transpose() * U_i;  // D = S^T U
      const Eigen::Matrix<double, NV, 1> u_i =
          tau.segment<NV>(joint.v_index) - S_i.transpose() * pA[i];  // u = tau - S^T pA
      const JointBlock Dinv_i = inverse_joint_inertia<NV>(D_i);
      data.D[i].topLeftCorner<NV, NV>() = D_i;
      Dinv[i].topLeftCorner<NV, NV>() = Dinv_i;
      u[i].head<NV>() = u_i;
      if (p >= 0) {
        // Ia = IA - U D^-1 U^T, pa = pA + Ia c + U D^-1 u (table 7.1), added to the parent's
        // IA and pA as they are (one frame for all bodies).
        // Ia c is formed as IA c - U D^-1 (U^T c), so that Ia is never stored.
        const Eigen::Matrix<double, 6, NV> UDinv = U_i * Dinv_i;
        IA[p] += IA[i];
        IA[p].noalias() -= UDinv * U_i.transpose();
        pA[p] += pA[i];
        pA[p].noalias() += IA[i] * c[i];
        pA[p].noalias() += UDinv * (u_i - U_i.transpose() * c[i]);
      }
    });
  }

  // Pass 3, outward: accelerations (table 7.1, third loop). Gravity enters as a fictitious
  // upward acceleration of the world, a_0 = -a_g (RBDA sec. 5.3).
  const Motion a_world = make_motion(Eigen::Vector3d::Zero(), -model.gravity);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.bodies[i].joint;
    const int p = model.bodies[i].parent;
    if (is_floating_root(model, i)) {
      // A floating base's S is oX_i, invertible, and nothing lies above it: S^T (IA a + pA) = tau
      // gives a = IA^-1 (oX_i^-T tau - pA) and qdd = S^-1 (a - a_world) (RBDA sec. 9.3's
      // floating-base ABA) in one 6x6 Cholesky solve, without forming U, D, D^-1 (about 900
      // multiplications for a 6-DOF joint).
      const Pose& oMi = data.oMi[i];
      const Force f = oMi.act_force(tau.segment<6>(joint.v_index)) - pA[i];
      acc[i] = Cholesky<6>(IA[i]).solve(f);
      qdd.segment<6>(joint.v_index) = oMi.inverse_act_motion(acc[i] - a_world);
      continue;
    }
    acc[i] = (p < 0 ? a_world : acc[p]) + c[i];  // a' = a_p + c (Xup = 1 in one frame)
    with_fixed_nv(joint.nv, [&](auto NV) {
      auto qdd_i = qdd.segment<NV>(joint.v_index);
      // qdd = D^-1 (u - U^T a'), a = a' + S qdd
      qdd_i.noalias() = Dinv[i].topLeftCorner<NV, NV>() *
                        (u[i].head<NV>() - U[i].leftCols<NV>().transpose() * acc[i]);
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
  world_kinematics(model, data, q, v);  // oMi, S and v_i = v_p + S qd (RBDA table 7.1)
  articulated_body_passes(model, data, v, tau);
}

void aba_after_kinematics(const Model& model, Data& data,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Ref<const Eigen::VectorXd>& tau) {
  check_size("aba_after_kinematics", "v", v.size(), model.nv);
  check_size("aba_after_kinematics", "tau", tau.size(), model.nv);
  articulated_body_passes(model, data, v, tau);
}

}  // namespace dyson::dynamics
