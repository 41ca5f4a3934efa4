// Data: every per-call quantity of the dynamics algorithms for one Model (Pinocchio's Data,
// MuJoCo's mjData). Sized once at construction so that the algorithms allocate nothing.
// Per-body vectors are indexed by body; body quantities are in body coordinates unless the name
// says otherwise (oMi: world-from-body pose).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "dynamics/joint.hpp"
#include "dynamics/model.hpp"
#include "dynamics/spatial.hpp"

namespace dyson::dynamics {

template <class T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

struct Data {
  explicit Data(const Model& model);

  // Kinematics (forward_kinematics, and the first pass of every algorithm).
  AlignedVector<SpatialTransform> Xup;  // body_X_parent = XJ * X_tree (RBDA sec. 4.2): rnea, crba
  AlignedVector<JointSubspace> S;       // motion subspace, body coordinates (constant: set here)
  // Where S_i is a block of the identity, S = [0; 1; 0] from row S_offset[i] (a hinge or slider
  // along a coordinate axis, a ball joint, a floating base), that row, else -1 (a skew axis).
  // ABA then reads U = IA S, D = S^T U and S^T pA as blocks instead of multiplying by S.
  std::vector<int> S_offset;
  AlignedVector<Pose> oMi;  // world-from-body pose
  AlignedVector<Motion> v;  // body spatial velocity, body coordinates
  // The same kinematics in WORLD coordinates at the world origin (the `o` prefix), as ABA uses it.
  AlignedVector<JointSubspace> oS;  // motion subspace, oX_i S_i
  AlignedVector<Motion> ov;         // body spatial velocity
  AlignedVector<Motion> a;          // body spatial acceleration (includes -gravity): rnea

  // Input: the external spatial force acting ON each body, in that body's coordinates at its
  // origin ([moment; force]). Zero after construction; aba() and rnea() read it, crba() does not.
  // Fill it with world_force_at_point() / world_force_at_body_point() (kinematics.hpp); the
  // caller clears it (setZero per entry) when the forces change.
  AlignedVector<Force> f_ext;

  // ABA (RBDA table 7.1), in world coordinates too (Pinocchio's oYaba): there a child's IA and
  // pA add to its parent's as they are, with no X^T IA X per joint. A floating base at the root
  // is solved from its IA directly: its oU, D, Dinv and u are left as they were.
  AlignedVector<Motion> oc;         // velocity-product acceleration c = cJ + v x vJ
  AlignedVector<Motion> oa;         // body spatial acceleration (includes -gravity)
  AlignedVector<Matrix6d> oIA;      // articulated-body inertia
  AlignedVector<Force> opA;         // articulated-body bias force
  AlignedVector<JointSubspace> oU;  // IA S
  AlignedVector<JointMatrix> D;     // S^T U (joint space: the same in any coordinates)
  AlignedVector<JointMatrix> Dinv;  // D^{-1}
  AlignedVector<JointVector> u;     // tau - S^T pA

  // RNEA (table 5.1) and CRBA (table 6.2).
  AlignedVector<Force> f;          // body force transmitted across the joint
  AlignedVector<Matrix6d> Ic;      // composite-rigid-body inertia
  AlignedVector<JointSubspace> F;  // CRBA's force block, walked up the tree

  Eigen::VectorXd qdd;  // nv: aba output
  Eigen::VectorXd tau;  // nv: rnea output
  Eigen::MatrixXd M;    // nv x nv: crba output
};

}  // namespace dyson::dynamics
