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
  // X = [E 0; 0 E] [1 0; -rx 1], so X^T I X first rotates each 3x3 block (R . R^T with R = E^T),
  // then shifts by r: with the rotated I' = [A B; B^T C], the result is
  //   [A + rx B^T - T rx, T; T^T, C] with T = B + rx C
  // (the expansion of A - B rx + rx B^T - rx C rx). Every product with rx is a column or row of
  // cross products (as Pinocchio's SE3actOn does), so no 6x6 matrix is formed: about 200
  // multiplications against 430 for two dense 6x6 products.
  const Eigen::Matrix3d R = E.transpose();
  Matrix6d I_A;
  auto A = I_A.topLeftCorner<3, 3>();
  auto T = I_A.topRightCorner<3, 3>();
  auto C = I_A.bottomRightCorner<3, 3>();
  Eigen::Matrix3d scratch;
  scratch.noalias() = R * I_B.topLeftCorner<3, 3>();
  A.noalias() = scratch * E;
  scratch.noalias() = R * I_B.topRightCorner<3, 3>();
  Eigen::Matrix3d B;
  B.noalias() = scratch * E;
  scratch.noalias() = R * I_B.bottomRightCorner<3, 3>();
  C.noalias() = scratch * E;
  for (int j = 0; j < 3; ++j) {
    T.col(j) = B.col(j) + r.cross(C.col(j));    // T = B + rx C
    A.col(j) += r.cross(B.row(j).transpose());  // + rx B^T (column j is r x B's row j)
  }
  for (int i = 0; i < 3; ++i) A.row(i) += r.cross(T.row(i).transpose()).transpose();  // - T rx
  I_A.bottomLeftCorner<3, 3>() = T.transpose();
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
