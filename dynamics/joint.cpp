#include "dynamics/joint.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace dyson::dynamics {
namespace {

// The quaternion (w, x, y, z) stored at q[at], normalised.
Eigen::Quaterniond read_quaternion(const Eigen::Ref<const Eigen::VectorXd>& q, int at) {
  Eigen::Quaterniond Q(q[at], q[at + 1], q[at + 2], q[at + 3]);
  Q.normalize();
  return Q;
}

void write_quaternion(const Eigen::Quaterniond& Q, Eigen::Ref<Eigen::VectorXd> q, int at) {
  q[at] = Q.w();
  q[at + 1] = Q.x();
  q[at + 2] = Q.y();
  q[at + 3] = Q.z();
}

// The unnormalised quaternion rate 0.5 Q (x) (0, omega), omega in the rotated (child) frame,
// written as (w, x, y, z) at qdot[at].
void write_quaternion_rate(const Eigen::Ref<const Eigen::VectorXd>& q, int at,
                           const Eigen::Vector3d& omega, Eigen::Ref<Eigen::VectorXd> qdot) {
  const Eigen::Quaterniond Q(q[at], q[at + 1], q[at + 2], q[at + 3]);
  const Eigen::Quaterniond rate = Q * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  write_quaternion(Eigen::Quaterniond(0.5 * rate.coeffs()), qdot, at);
}

// exp of the rotation vector phi as a unit quaternion (cos |phi|/2, sin(|phi|/2) phi/|phi|).
// The SO(3) exponential of a rotation vector phi as a unit quaternion, and the coefficients of its
// left Jacobian V = 1 + a phi^ + b phi^2: the SE(3) exponential of a body twist (phi, u)
// translates by V u (Murray, Li and Sastry, eq. 2.36; Barfoot's J). One sine and cosine of
// theta / 2 serve both: 1 - cos theta = 2 s^2 (no cancellation) and sin theta = 2 s c.
struct So3Exp {
  Eigen::Quaterniond rotation;
  double a, b;
  // V u without forming V.
  Eigen::Vector3d left_jacobian_times(const Eigen::Vector3d& phi, const Eigen::Vector3d& u) const {
    const Eigen::Vector3d phi_u = phi.cross(u);
    return u + a * phi_u + b * phi.cross(phi_u);
  }
};

So3Exp so3_exp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  if (theta < 1e-4) {  // Taylor series (errors below 1e-17)
    const double t2 = theta * theta;
    const double k = 0.5 - t2 / 48.0;  // sin(theta/2) / theta
    return {Eigen::Quaterniond(1.0 - t2 / 8.0, k * phi.x(), k * phi.y(), k * phi.z()),
            0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0};
  }
  const double s = std::sin(0.5 * theta), c = std::cos(0.5 * theta);
  const double k = s / theta;
  return {Eigen::Quaterniond(c, k * phi.x(), k * phi.y(), k * phi.z()), 2.0 * k * k,
          (theta - 2.0 * s * c) / (theta * theta * theta)};
}

// 0, 1 or 2 when a unit axis is exactly that coordinate axis, else -1.
int coordinate_axis(const Eigen::Vector3d& a) {
  return a.x() == 1.0 ? 0 : a.y() == 1.0 ? 1 : a.z() == 1.0 ? 2 : -1;
}

// E = E_k(angle) E, where E_k = R_k(angle)^T is spatial_v2's rx/ry/rz (the coordinate transform
// of a rotation by +angle about coordinate axis k): rows a and b of E, the other two axes in
// cyclic order, turn by the angle. With E = 1 on entry this forms E_k itself.
void turn_rows(int k, double angle, Eigen::Matrix3d& E) {
  const double s = std::sin(angle), c = std::cos(angle);
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const Eigen::RowVector3d row_a = E.row(a), row_b = E.row(b);
  E.row(a) = c * row_a + s * row_b;
  E.row(b) = c * row_b - s * row_a;
}

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    case JointType::spherical: return "spherical";
    case JointType::floating: return "floating";
  }
  return "unknown";
}

int joint_nq(JointType type) {
  switch (type) {
    case JointType::revolute:
    case JointType::prismatic: return 1;
    case JointType::spherical: return 4;
    case JointType::floating: return 7;
  }
  return 0;
}

int joint_nv(JointType type) {
  switch (type) {
    case JointType::revolute:
    case JointType::prismatic: return 1;
    case JointType::spherical: return 3;
    case JointType::floating: return 6;
  }
  return 0;
}

Eigen::Matrix3d axis_angle_rotation(const Eigen::Vector3d& axis, double angle) {
  // R = c 1 + s [a]x + (1 - c) a a^T, the same as 1 + s [a]x + (1 - c) [a]x^2 for a unit axis
  // without the 3x3 product.
  const double s = std::sin(angle), c = std::cos(angle);
  Eigen::Matrix3d R = (1.0 - c) * axis * axis.transpose();
  R.diagonal().array() += c;
  const Eigen::Vector3d sa = s * axis;
  R(0, 1) -= sa.z();
  R(1, 0) += sa.z();
  R(0, 2) += sa.y();
  R(2, 0) -= sa.y();
  R(1, 2) -= sa.x();
  R(2, 1) += sa.x();
  return R;
}

SpatialTransform joint_transform(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int at = joint.q_index;
  switch (joint.type) {
    case JointType::revolute: {
      // The child frame is the joint frame rotated by +q about the axis; E maps parent
      // coordinates into child coordinates, hence the transpose. About a coordinate axis (most
      // robots' hinges) E is spatial_v2's rx/ry/rz: one sincos, no products.
      const int k = coordinate_axis(joint.axis);
      if (k < 0)
        return SpatialTransform::rotation(axis_angle_rotation(joint.axis, q[at]).transpose());
      SpatialTransform X;
      turn_rows(k, q[at], X.E);
      return X;
    }
    case JointType::prismatic: return SpatialTransform::translation(joint.axis * q[at]);
    case JointType::spherical:
      return SpatialTransform::rotation(read_quaternion(q, at).toRotationMatrix().transpose());
    case JointType::floating:
      return {read_quaternion(q, at + 3).toRotationMatrix().transpose(), q.segment<3>(at)};
  }
  return SpatialTransform::identity();
}

SpatialTransform joint_transform(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const SpatialTransform& X_tree) {
  if (joint.type == JointType::revolute) {
    const int k = coordinate_axis(joint.axis);
    if (k >= 0) {  // rx(q) * X_tree: XJ has no translation, so r stays X_tree's
      SpatialTransform X = X_tree;
      turn_rows(k, q[joint.q_index], X.E);
      return X;
    }
  }
  return joint_transform(joint, q) * X_tree;
}

void apply_joint_motion(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q, Pose& M) {
  const int at = joint.q_index;
  switch (joint.type) {
    case JointType::revolute: {
      // The child frame is the joint frame rotated by +q about the axis: M.rotation * R(q).
      const int k = coordinate_axis(joint.axis);
      if (k < 0) {
        M.rotation = M.rotation * axis_angle_rotation(joint.axis, q[at]);
      } else {  // R_k(q) turns columns a and b (the other two axes in cyclic order)
        const double s = std::sin(q[at]), c = std::cos(q[at]);
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const Eigen::Vector3d col_a = M.rotation.col(a), col_b = M.rotation.col(b);
        M.rotation.col(a) = c * col_a + s * col_b;
        M.rotation.col(b) = c * col_b - s * col_a;
      }
      return;
    }
    case JointType::prismatic: M.translation += M.rotation * (joint.axis * q[at]); return;
    case JointType::spherical:
      M.rotation = M.rotation * read_quaternion(q, at).toRotationMatrix();
      return;
    case JointType::floating:
      M.translation += M.rotation * q.segment<3>(at);
      M.rotation = M.rotation * read_quaternion(q, at + 3).toRotationMatrix();
      return;
  }
}

void motion_subspace(const Joint& joint, JointSubspace& S) {
  S.setZero(6, joint.nv);
  switch (joint.type) {
    case JointType::revolute: S.block<3, 1>(0, 0) = joint.axis; break;
    case JointType::prismatic: S.block<3, 1>(3, 0) = joint.axis; break;
    case JointType::spherical: S.topRows<3>().setIdentity(); break;
    case JointType::floating: S.setIdentity(); break;
  }
}

void joint_configuration_derivative(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& v,
                                    Eigen::Ref<Eigen::VectorXd> qdot) {
  const int iq = joint.q_index, iv = joint.v_index;
  switch (joint.type) {
    case JointType::revolute:
    case JointType::prismatic: qdot[iq] = v[iv]; break;
    case JointType::spherical: write_quaternion_rate(q, iq, v.segment<3>(iv), qdot); break;
    case JointType::floating:
      // dp/dt = R v_linear: the body-coordinate origin velocity rotated into the parent frame.
      qdot.segment<3>(iq) = read_quaternion(q, iq + 3) * Eigen::Vector3d(v.segment<3>(iv + 3));
      write_quaternion_rate(q, iq + 3, v.segment<3>(iv), qdot);
      break;
  }
}

void joint_integrate(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
                     Eigen::Ref<Eigen::VectorXd> q_out) {
  const int iq = joint.q_index, iv = joint.v_index;
  switch (joint.type) {
    case JointType::revolute:
    case JointType::prismatic: q_out[iq] = q[iq] + dt * v[iv]; break;
    case JointType::spherical: {
      const Eigen::Vector3d phi = dt * v.segment<3>(iv);
      write_quaternion((read_quaternion(q, iq) * so3_exp(phi).rotation).normalized(), q_out, iq);
      break;
    }
    case JointType::floating: {
      // SE(3) exp of the constant body twist: R' = R exp(phi), p' = p + R V(phi) (v_linear dt).
      const Eigen::Vector3d phi = dt * v.segment<3>(iv);
      const Eigen::Quaterniond Q = read_quaternion(q, iq + 3);
      const So3Exp exp = so3_exp(phi);
      const Eigen::Vector3d step = exp.left_jacobian_times(phi, dt * v.segment<3>(iv + 3));
      q_out.segment<3>(iq) = q.segment<3>(iq) + Q * step;
      write_quaternion((Q * exp.rotation).normalized(), q_out, iq + 3);
      break;
    }
  }
}

void joint_normalize(const Joint& joint, Eigen::Ref<Eigen::VectorXd> q) {
  switch (joint.type) {
    case JointType::revolute:
    case JointType::prismatic: break;
    case JointType::spherical: q.segment<4>(joint.q_index).normalize(); break;
    case JointType::floating: q.segment<4>(joint.q_index + 3).normalize(); break;
  }
}

void joint_neutral(const Joint& joint, Eigen::Ref<Eigen::VectorXd> q) {
  auto slice = q.segment(joint.q_index, joint.nq);
  slice.setZero();
  if (joint.type == JointType::spherical) slice[0] = 1.0;
  if (joint.type == JointType::floating) slice[3] = 1.0;
}

void invert_joint_inertia(const JointMatrix& D, JointMatrix& Dinv) {
  if (D.rows() == 1) {
    Dinv.resize(1, 1);
    Dinv(0, 0) = 1.0 / D(0, 0);
  } else {
    Dinv = D.inverse();
  }
}

}  // namespace dyson::dynamics
