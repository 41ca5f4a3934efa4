// Joint models (RBDA section 4.4, table 4.1, Featherstone's jcalc).
//
// A joint owns nq configuration and nv velocity coordinates at q_index / v_index. The algorithms
// see a joint only through joint_transform() and motion_subspace(): the joint transform XJ(q) and
// the motion subspace S (6 x nv, at most 6 columns, fixed maximum size so nothing allocates).
// Joints with nq != nv (spherical, floating: quaternions) fit this interface unchanged; only this
// file pair grows a case. Revolute and prismatic joints have a constant S and cJ = 0.
#pragma once

#include <Eigen/Core>

#include "dynamics/spatial.hpp"

namespace dyson::dynamics {

enum class JointType { revolute, prismatic };

// Motion subspace S (RBDA sec. 4.4), force-transmission blocks U = IA S, and the like.
using JointSubspace = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
// nv x nv joint-space blocks (D in ABA, a mass-matrix block in CRBA).
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
// nv joint-space vectors (u in ABA).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;

struct Joint {
  JointType type = JointType::revolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in joint-frame coordinates
  int q_index = 0;
  int v_index = 0;
  int nq = 1;
  int nv = 1;
};

const char* to_string(JointType type);
// nq and nv of a joint type.
int joint_nq(JointType type);
int joint_nv(JointType type);

// XJ = child_X_jointframe for the joint's own slice of q (RBDA table 4.1: rot(E) for revolute,
// xlt(axis q) for prismatic).
SpatialTransform joint_transform(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q);
// S in child coordinates; S is resized to 6 x nv (within its fixed maximum, no allocation).
void motion_subspace(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                     JointSubspace& S);

// Dinv = D^{-1} for a joint-space inertia block D (ABA's D_i, RBDA table 7.1). A 1-DOF joint
// takes the scalar reciprocal; larger blocks use a fixed-maximum-size LU (no allocation).
void invert_joint_inertia(const JointMatrix& D, JointMatrix& Dinv);

// Rotation matrix of angle `angle` about unit axis `axis` (Rodrigues), active (child-to-parent).
Eigen::Matrix3d axis_angle_rotation(const Eigen::Vector3d& axis, double angle);

}  // namespace dyson::dynamics
