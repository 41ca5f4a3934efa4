// Spatial (6D) vector algebra after Featherstone, "Rigid Body Dynamics Algorithms" (RBDA), ch. 2.
//
// Conventions (as in the book and spatial_v2):
//  * A motion vector is [angular; linear], a force vector is [moment; force], both expressed in
//    some body's coordinates at that body's origin.
//  * SpatialTransform (E, r) is the Plücker transform B_X_A from frame A to frame B, where E
//  rotates
//    A coordinates into B coordinates and r is the position of B's origin in A coordinates
//    (RBDA sec. 2.8: X = [E 0; -E rx E]).
//  * Pose (rotation, translation) is the homogeneous world-from-body map (Pinocchio's oMi):
//    x_world = rotation * x_body + translation. It equals the transform body_X_world with
//    E = rotation^T and r = translation.
// Everything is fixed-size so that no algorithm allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace dyson::dynamics {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Motion = Vector6d;  // [omega; v]
using Force = Vector6d;   // [n; f]

// The 3x3 cross-product matrix: skew(a) * b == a.cross(b).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

inline Motion make_motion(const Eigen::Vector3d& angular, const Eigen::Vector3d& linear) {
  Motion m;
  m << angular, linear;
  return m;
}

// Spatial cross product for motion vectors, RBDA sec. 2.9: crm(v) = [wx 0; vx wx].
Matrix6d crm(const Motion& v);
// Spatial cross product for force vectors, RBDA sec. 2.9: crf(v) = -crm(v)^T.
Matrix6d crf(const Motion& v);
// v x m without forming the 6x6 matrix (the algorithms' hot path, so inline).
inline Motion cross_motion(const Motion& v, const Motion& m) {
  // [w x mw; w x mv + vv x mw]
  const Eigen::Vector3d w = v.head<3>();
  Motion out;
  out.head<3>() = w.cross(m.head<3>());
  out.tail<3>() = w.cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}
// v x* f without forming the 6x6 matrix.
inline Force cross_force(const Motion& v, const Force& f) {
  // [w x n + vv x f; w x f]
  const Eigen::Vector3d w = v.head<3>();
  Force out;
  out.head<3>() = w.cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = w.cross(f.tail<3>());
  return out;
}

// Plücker transform B_X_A (see the file comment).
struct SpatialTransform {
  Eigen::Matrix3d E = Eigen::Matrix3d::Identity();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();

  static SpatialTransform identity() { return {}; }
  // Featherstone's rot(E) and xlt(r).
  static SpatialTransform rotation(const Eigen::Matrix3d& E_BA) {
    return {E_BA, Eigen::Vector3d::Zero()};
  }
  static SpatialTransform translation(const Eigen::Vector3d& r_A) {
    return {Eigen::Matrix3d::Identity(), r_A};
  }

  // X * m (RBDA sec. 2.8, without forming the 6x6 matrix).
  Motion apply_motion(const Motion& m) const;
  // X^* f = X^{-T} f (RBDA sec. 2.8).
  Force apply_force(const Force& f) const;
  // X^{-1} m: a motion in B coordinates expressed in A coordinates.
  Motion inverse_apply_motion(const Motion& m) const;
  // X^T f: a force in B coordinates expressed in A coordinates (used to pass forces to parents).
  Force transpose_apply_force(const Force& f) const;

  SpatialTransform inverse() const;
  // The 6x6 motion-transform matrix.
  Matrix6d matrix() const;
  // X^T I X: a symmetric inertia (rigid or articulated) in B coordinates, expressed in A.
  // Precondition: I_B is symmetric (only its upper blocks and the lower-right block are read).
  Matrix6d transpose_transform_inertia(const Matrix6d& I_B) const;
};

// The small transform operations are inline: they sit in every algorithm's inner loop.
inline Motion SpatialTransform::apply_motion(const Motion& m) const {
  const Eigen::Vector3d w = m.head<3>();
  return make_motion(E * w, E * (m.tail<3>() - r.cross(w)));
}

inline Force SpatialTransform::apply_force(const Force& f) const {
  const Eigen::Vector3d lin = f.tail<3>();
  return make_motion(E * (f.head<3>() - r.cross(lin)), E * lin);
}

inline Motion SpatialTransform::inverse_apply_motion(const Motion& m) const {
  const Eigen::Vector3d w = E.transpose() * m.head<3>();
  return make_motion(w, E.transpose() * m.tail<3>() + r.cross(w));
}

inline Force SpatialTransform::transpose_apply_force(const Force& f) const {
  const Eigen::Vector3d lin = E.transpose() * f.tail<3>();
  return make_motion(E.transpose() * f.head<3>() + r.cross(lin), lin);
}

// Composition: (C_X_B * B_X_A) == C_X_A.
inline SpatialTransform operator*(const SpatialTransform& X_CB, const SpatialTransform& X_BA) {
  // C's origin in A coordinates is B's origin plus C's offset from B rotated back into A.
  return {X_CB.E * X_BA.E, X_BA.r + X_BA.E.transpose() * X_CB.r};
}

// World-from-body rigid pose (oMi style).
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d act(const Eigen::Vector3d& x_body) const {
    return rotation * x_body + translation;
  }
  // The equivalent Plücker transform body_X_world.
  SpatialTransform to_transform_from_world() const { return {rotation.transpose(), translation}; }
  // body_X_parent (Featherstone's Xup) read as a pose: parent-from-body.
  static Pose from_transform(const SpatialTransform& X_body_parent) {
    return {X_body_parent.E.transpose(), X_body_parent.r};
  }
  // world_X_body m: a motion in body coordinates at the body origin, expressed in world
  // coordinates at the world origin (RBDA sec. 2.8 with E = rotation^T, r = -translation in body
  // coordinates): [R w; R v + p x R w].
  Motion act_motion(const Motion& m) const;
  // world_X_body^* f: the same for a force: [R n + p x R f; R f].
  Force act_force(const Force& f) const;
  // body_X_world m, the inverse of act_motion(): [R^T w; R^T (v - p x w)].
  Motion inverse_act_motion(const Motion& m) const;
};

inline Motion Pose::act_motion(const Motion& m) const {
  const Eigen::Vector3d w = rotation * m.head<3>();
  return make_motion(w, rotation * m.tail<3>() + translation.cross(w));
}

inline Force Pose::act_force(const Force& f) const {
  const Eigen::Vector3d lin = rotation * f.tail<3>();
  return make_motion(rotation * f.head<3>() + translation.cross(lin), lin);
}

inline Motion Pose::inverse_act_motion(const Motion& m) const {
  const Eigen::Vector3d w = m.head<3>();
  return make_motion(rotation.transpose() * w,
                     rotation.transpose() * (m.tail<3>() - translation.cross(w)));
}

// Composition: (oMp * pMi) == oMi.
inline Pose operator*(const Pose& a, const Pose& b) {
  return {a.rotation * b.rotation, a.rotation * b.translation + a.translation};
}

// A rigid body's inertia as (mass, COM c, rotational inertia I_c about the COM), all in the body's
// coordinates (RBDA eq. 2.63).
struct SpatialInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();

  // RBDA eq. 2.63: [I_c + m cx cx^T, m cx; m cx^T, m 1].
  Matrix6d matrix() const;
  // The same body expressed in the coordinates of frame A, given the transform B_X_A from A to
  // this body's frame B (used to merge fixed-joint children into their parent).
  SpatialInertia expressed_in_parent(const SpatialTransform& X_BA) const;
};

// Two rigid bodies welded together (same coordinates): masses add, the COM is the weighted mean,
// and the parallel-axis theorem moves each rotational inertia to the new COM.
SpatialInertia operator+(const SpatialInertia& a, const SpatialInertia& b);

}  // namespace dyson::dynamics
