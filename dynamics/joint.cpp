#include "dynamics/joint.hpp"

#include <cmath>

#include <Eigen/LU>

namespace dyson::dynamics {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
  }
  return "unknown";
}

int joint_nq(JointType) {
  return 1;
}
int joint_nv(JointType) {
  return 1;
}

Eigen::Matrix3d axis_angle_rotation(const Eigen::Vector3d& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle);
  const Eigen::Matrix3d ax = skew(axis);
  return Eigen::Matrix3d::Identity() + s * ax + (1.0 - c) * ax * ax;
}

SpatialTransform joint_transform(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const double qi = q[joint.q_index];
  switch (joint.type) {
    case JointType::revolute:
      // The child frame is the joint frame rotated by +q about the axis; E maps parent
      // coordinates into child coordinates, hence the transpose.
      return SpatialTransform::rotation(axis_angle_rotation(joint.axis, qi).transpose());
    case JointType::prismatic: return SpatialTransform::translation(joint.axis * qi);
  }
  return SpatialTransform::identity();
}

void motion_subspace(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>&,
                     JointSubspace& S) {
  S.setZero(6, joint.nv);
  switch (joint.type) {
    case JointType::revolute: S.block<3, 1>(0, 0) = joint.axis; break;
    case JointType::prismatic: S.block<3, 1>(3, 0) = joint.axis; break;
  }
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
