#include "dynamics/spatial.hpp"

namespace dyson::dynamics {

Matrix6d crm(const Motion& v) {
  const Eigen::Matrix3d wx = skew(v.head<3>());
  Matrix6d m;
  m << wx, Eigen::Matrix3d::Zero(), skew(v.tail<3>()), wx;
  return m;
}

Matrix6d crf(const Motion& v) {
  return -crm(v).transpose();
}

SpatialTransform SpatialTransform::inverse() const {
  return {E.transpose(), -(E * r)};
}

Matrix6d SpatialTransform::matrix() const {
  Matrix6d X;
  X << E, Eigen::Matrix3d::Zero(), -E * skew(r), E;
  return X;
}

Matrix6d SpatialTransform::transpose_transform_inertia(const Matrix6d& I_B) const {
  // X = [E 0; 0 E] [1 0; -rx 1], so X^T I X first rotates each 3x3 block (E^T . E), then shifts
  // by r: with I' = [A B; B^T C], the result is [A - B rx + rx B^T - rx C rx, B + rx C; sym, C].
  // Block-wise this is about half the flops of two 6x6 products.
  const Eigen::Matrix3d Et = E.transpose();
  const Eigen::Matrix3d A0 = I_B.topLeftCorner<3, 3>(), B0 = I_B.topRightCorner<3, 3>(),
                        C0 = I_B.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d A = Et * (A0 * E), B = Et * (B0 * E), C = Et * (C0 * E);
  const Eigen::Matrix3d rx = skew(r);
  const Eigen::Matrix3d B_shifted = B + rx * C;  // top-right block
  Matrix6d I_A;
  I_A.topLeftCorner<3, 3>() = A - B * rx + rx * B.transpose() - rx * C * rx;
  I_A.topRightCorner<3, 3>() = B_shifted;
  I_A.bottomLeftCorner<3, 3>() = B_shifted.transpose();
  I_A.bottomRightCorner<3, 3>() = C;
  return I_A;
}

Matrix6d SpatialInertia::matrix() const {
  const Eigen::Matrix3d cx = skew(com);
  Matrix6d I;
  I << inertia_com + mass * cx * cx.transpose(), mass * cx, mass * cx.transpose(),
      mass * Eigen::Matrix3d::Identity();
  return I;
}

SpatialInertia SpatialInertia::expressed_in_parent(const SpatialTransform& X_BA) const {
  const Eigen::Matrix3d R_AB = X_BA.E.transpose();
  return {mass, R_AB * com + X_BA.r, R_AB * inertia_com * R_AB.transpose()};
}

SpatialInertia operator+(const SpatialInertia& a, const SpatialInertia& b) {
  SpatialInertia sum;
  sum.mass = a.mass + b.mass;
  if (sum.mass > 0.0) sum.com = (a.mass * a.com + b.mass * b.com) / sum.mass;
  // Parallel axis: skew(d) * skew(d)^T == |d|^2 1 - d d^T.
  const Eigen::Matrix3d da = skew(a.com - sum.com), db = skew(b.com - sum.com);
  sum.inertia_com =
      a.inertia_com + a.mass * da * da.transpose() + b.inertia_com + b.mass * db * db.transpose();
  return sum;
}

}  // namespace dyson::dynamics
