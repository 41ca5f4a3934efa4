// Joint models (RBDA section 4.4, table 4.1, Featherstone's jcalc).
//
// A joint owns nq configuration and nv velocity coordinates at q_index / v_index. The algorithms
// see a joint only through joint_transform() and motion_subspace(): the joint transform XJ(q) and
// the motion subspace S (6 x nv, at most 6 columns, fixed maximum size so nothing allocates).
// Every joint here has a constant S in child coordinates, so cJ = dS/dt qd = 0 (RBDA sec. 4.4).
// The switch on the joint type lives in joint.cpp only.
//
// Coordinates per joint type (quaternions are stored w first: (w, x, y, z), everywhere):
//  * revolute:  nq = nv = 1, q = angle about `axis` (rad), v = its rate.
//  * prismatic: nq = nv = 1, q = displacement along `axis` (m), v = its rate.
//  * spherical: nq = 4, nv = 3. q = unit quaternion (w, x, y, z) of the rotation parent_R_child
//    (child-to-parent, active); v = angular velocity of the child relative to the parent, in CHILD
//    coordinates. S = [1; 0], no singularity.
//  * floating:  nq = 7, nv = 6. q = (p, Q): p = position of the child origin in parent
//    coordinates (m), Q = unit quaternion (w, x, y, z) of parent_R_child. v = the child's spatial
//    velocity relative to the parent in CHILD coordinates, angular first (Featherstone's order):
//    v = [omega_child; v_origin_child], v_origin_child = R^T dp/dt. S = 1 (6 x 6). Note this is
//    neither MuJoCo's free joint (linear velocity in world coordinates first, then angular in body
//    coordinates) nor Pinocchio's free flyer (body coordinates, linear first); see
//    docs/dynamics.md for the conversions.
// joint_transform() normalises the quaternion it reads (as MuJoCo does), so a slightly denormalised
// q (an RK4 stage, say) still gives a rotation; keep q unit with normalize_configuration().
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "dynamics/spatial.hpp"

namespace dyson::dynamics {

enum class JointType { revolute, prismatic, spherical, floating };

// Motion subspace S (RBDA sec. 4.4), force-transmission blocks U = IA S, and the like.
using JointSubspace = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
// nv x nv joint-space blocks (D in ABA, a mass-matrix block in CRBA).
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
// nv joint-space vectors (u in ABA).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;

// A spring-damper limit on a 1-DOF joint's coordinate (a force element: the dynamics algorithms do
// not apply it, joint_forces does). Without a limit, lower = -inf and upper = +inf.
struct JointLimit {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double stiffness = 0.0;  // N m / rad or N / m, per unit of penetration beyond the limit
  double damping = 0.0;    // N m s / rad or N s / m, while beyond the limit
  bool enabled() const {
    return lower > -std::numeric_limits<double>::infinity() ||
           upper < std::numeric_limits<double>::infinity();
  }
};

// Internal joint friction (a force element too), per velocity coordinate of the joint.
struct JointFriction {
  double viscous = 0.0;  // N m s / rad or N s / m
  double coulomb = 0.0;  // N m or N
};

struct Joint {
  JointType type = JointType::revolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in joint-frame coordinates (1-DOF)
  int q_index = 0;
  int v_index = 0;
  int nq = 1;
  int nv = 1;
  JointLimit limit;  // revolute and prismatic only
  JointFriction friction;
};

const char* to_string(JointType type);
// nq and nv of a joint type.
int joint_nq(JointType type);
int joint_nv(JointType type);
// True for the joints whose configuration holds a quaternion (nq != nv).
inline bool has_quaternion(JointType type) {
  return type == JointType::spherical || type == JointType::floating;
}

// Calls f(std::integral_constant<int, NV>{}) with NV = nv for the joint sizes that exist (1, 3, 6),
// so that an algorithm's per-body step is written once and compiled for each size with fixed-size
// Eigen blocks (`S.leftCols<NV>()`), which Eigen unrolls. This switches on a dimension, not on a
// joint type: the joint's own behaviour stays behind joint_transform() and motion_subspace().
template <class F>
inline void with_fixed_nv(int nv, F&& f) {
  switch (nv) {
    case 1: f(std::integral_constant<int, 1>{}); return;
    case 3: f(std::integral_constant<int, 3>{}); return;
    case 6: f(std::integral_constant<int, 6>{}); return;
  }
  throw std::logic_error("with_fixed_nv: no joint has nv = " + std::to_string(nv));
}

// XJ = child_X_jointframe for the joint's own slice of q (RBDA table 4.1: rot(E) for revolute,
// xlt(axis q) for prismatic, rot(R^T) for spherical, rot(R^T) xlt(p) for floating). q is the whole
// configuration vector.
SpatialTransform joint_transform(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q);
// XJ(q) * X_tree = body_X_parent (Featherstone's Xup, RBDA sec. 4.2) without forming XJ: a hinge
// about a coordinate axis turns two rows of X_tree's E (12 multiplications, not 27) and keeps its
// r.
SpatialTransform joint_transform(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const SpatialTransform& X_tree);
// M = M * jointframe_M_child(q): moves the pose of the joint frame (world-from-jointframe, say)
// to the child's by the joint's own motion, the pose form of XJ(q)^-1 (table 4.1). A hinge about
// a coordinate axis turns two columns of M.rotation (12 multiplications, not 27).
void apply_joint_motion(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q, Pose& M);
// S in child coordinates; S is resized to 6 x nv (within its fixed maximum, no allocation).
void motion_subspace(const Joint& joint, JointSubspace& S);

// Configuration-space operations on the joint's slices of the whole q and v vectors:
// dq/dt from v (quaternion rate 0.5 Q (x) (0, omega), and dp/dt = R v_linear for floating).
void joint_configuration_derivative(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& v,
                                    Eigen::Ref<Eigen::VectorXd> qdot);
// q_out = q moved along the constant velocity v for dt, exactly on the manifold: Q exp(omega dt)
// for a quaternion, the SE(3) exponential of the body twist for floating.
void joint_integrate(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
                     Eigen::Ref<Eigen::VectorXd> q_out);
// Normalises the joint's quaternion (no-op for 1-DOF joints).
void joint_normalize(const Joint& joint, Eigen::Ref<Eigen::VectorXd> q);
// The neutral configuration: 0, identity quaternion, origin.
void joint_neutral(const Joint& joint, Eigen::Ref<Eigen::VectorXd> q);

// Dinv = D^{-1} for a joint-space inertia block D (ABA's D_i, RBDA table 7.1). A 1-DOF joint
// takes the scalar reciprocal; larger blocks use a fixed-maximum-size LU (no allocation).
void invert_joint_inertia(const JointMatrix& D, JointMatrix& Dinv);

// Rotation matrix of angle `angle` about unit axis `axis` (Rodrigues), active (child-to-parent).
Eigen::Matrix3d axis_angle_rotation(const Eigen::Vector3d& axis, double angle);

}  // namespace dyson::dynamics
