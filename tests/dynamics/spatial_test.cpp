#include "dynamics/spatial.hpp"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "dynamics/joint.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::random_vector;
using testing::vectors_near;

SpatialTransform random_transform(std::mt19937& rng) {
  return {axis_angle_rotation(random_vector(3, rng).normalized(), 2.0), random_vector(3, rng, 2.0)};
}

// The matrix-free transform operations agree with the 6x6 Plücker matrix and its inverse/transpose.
TEST(Spatial, TransformOperationsMatchMatrixForm) {
  std::mt19937 rng(31);
  const SpatialTransform X = random_transform(rng);
  const Matrix6d Xm = X.matrix();
  const Vector6d m = random_vector(6, rng), f = random_vector(6, rng);
  EXPECT_TRUE(vectors_near(X.apply_motion(m), Xm * m, 1e-14));
  EXPECT_TRUE(vectors_near(X.apply_force(f), Xm.inverse().transpose() * f, 1e-13));
  EXPECT_TRUE(vectors_near(X.inverse_apply_motion(m), Xm.inverse() * m, 1e-13));
  EXPECT_TRUE(vectors_near(X.transpose_apply_force(f), Xm.transpose() * f, 1e-13));
  EXPECT_LT((X.inverse().matrix() - Xm.inverse()).norm(), 1e-13);
  const Matrix6d A = Matrix6d::Random(), I = A * A.transpose();  // any symmetric 6x6
  EXPECT_LT((X.transpose_transform_inertia(I) - Xm.transpose() * I * Xm).norm(), 1e-12);
}

// Composition matches the matrix product, and X * X^-1 is the identity.
TEST(Spatial, CompositionAndInverse) {
  std::mt19937 rng(32);
  const SpatialTransform A = random_transform(rng), B = random_transform(rng);
  EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).norm(), 1e-13);
  EXPECT_LT(((A * A.inverse()).matrix() - Matrix6d::Identity()).norm(), 1e-13);
}

// Power m . f is invariant under a change of coordinates (motion and force transforms are dual).
TEST(Spatial, PowerIsFrameInvariant) {
  std::mt19937 rng(33);
  const SpatialTransform X = random_transform(rng);
  const Vector6d m = random_vector(6, rng), f = random_vector(6, rng);
  EXPECT_NEAR(X.apply_motion(m).dot(X.apply_force(f)), m.dot(f), 1e-13);
}

// crf = -crm^T, and the matrix-free cross products agree with crm/crf.
TEST(Spatial, CrossProducts) {
  std::mt19937 rng(34);
  const Vector6d v = random_vector(6, rng), m = random_vector(6, rng);
  EXPECT_LT((crf(v) + crm(v).transpose()).norm(), 1e-15);
  EXPECT_TRUE(vectors_near(cross_motion(v, m), crm(v) * m, 1e-15));
  EXPECT_TRUE(vectors_near(cross_force(v, m), crf(v) * m, 1e-15));
  EXPECT_NEAR(cross_motion(v, v).norm(), 0.0, 1e-15);  // v x v = 0
}

// Welding two bodies adds their 6x6 inertias, and re-expressing an inertia is X^T I X.
TEST(Spatial, InertiaSumAndChangeOfFrame) {
  std::mt19937 rng(35);
  auto random_inertia = [&] {
    const Eigen::Matrix3d A = Eigen::Matrix3d::Random();
    return SpatialInertia{1.0 + static_cast<double>(rng() % 3), random_vector(3, rng),
                          A * A.transpose() + Eigen::Matrix3d::Identity()};
  };
  const SpatialInertia a = random_inertia(), b = random_inertia();
  EXPECT_LT(((a + b).matrix() - (a.matrix() + b.matrix())).norm(), 1e-12);
  const SpatialTransform X = random_transform(rng);
  EXPECT_LT(
      (a.expressed_in_parent(X).matrix() - X.matrix().transpose() * a.matrix() * X.matrix()).norm(),
      1e-12);
}

}  // namespace
}  // namespace dyson::dynamics
