// The articulated-body model: a tree of rigid bodies, each attached to its parent by one movable
// joint (RBDA ch. 4: parent array lambda(i), X_tree, joint type, spatial inertia).
//
// A Model is built once (by load_urdf() or add_body()) and is const afterwards; all scratch space
// lives in Data (see data.hpp). Bodies are in topological order: parent[i] < i, -1 = the fixed
// world. Body i carries joint i, so a joint index is also a body index. A floating base is body 0
// with a JointType::floating joint to the world.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics/joint.hpp"
#include "dynamics/spatial.hpp"
#include "dynamics/visual.hpp"

namespace dyson::dynamics {

struct Body {
  std::string name;
  int parent = -1;                // index of the parent body, -1 for the world
  Joint joint;                    // between the parent and this body
  SpatialTransform X_tree;        // jointframe_X_parent: the joint placement X_T (RBDA sec. 4.2)
  SpatialInertia inertia;         // in this body's coordinates
  Matrix6d I = Matrix6d::Zero();  // inertia.matrix(), cached for the algorithms
};

// How the URDF root link is attached to the world.
enum class BaseType { fixed, floating };

// A named point on a body: one that can touch the terrain (the URDF extension's
// <dyson:contact>), or a probe that senses the terrain under it (<dyson:probe>).
struct ContactPoint {
  std::string name;
  int body = 0;                                     // body index
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // in that body's coordinates
};

struct Model {
  std::string name;
  std::vector<Body> bodies;  // topological order
  int nq = 0;
  int nv = 0;
  BaseType base = BaseType::fixed;
  std::vector<ContactPoint> contact_points;  // in declaration order
  std::vector<ContactPoint> probes;          // terrain probes (sensors only), in order
  std::vector<Visual> visuals;  // the URDF's <visual> shapes, in link visiting order (visual.hpp)
  // One entry per movable joint, in joint-index order (== body order).
  std::vector<std::string> joint_names;
  std::vector<int> joint_q_index;
  std::vector<int> joint_v_index;
  std::vector<std::string> body_names;
  // Per velocity coordinate, copies of each joint's Joint::friction (viscous and Coulomb), for
  // vectorised use: joint_damping[k] = viscous, joint_friction[k] = Coulomb.
  Eigen::VectorXd joint_damping;             // nv
  Eigen::VectorXd joint_friction;            // nv
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // world frame, m/s^2

  int num_bodies() const { return static_cast<int>(bodies.size()); }
  // Index of the joint named `joint_name`, or -1.
  int find_joint(std::string_view joint_name) const;
  // Index of the body named `body_name`, or -1.
  int find_body(std::string_view body_name) const;
};

// What add_body() needs to append one body.
struct BodySpec {
  std::string body_name;
  std::string joint_name;
  int parent = -1;
  JointType type = JointType::revolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // normalised by add_body
  SpatialTransform X_tree;
  SpatialInertia inertia;
  JointLimit limit;        // revolute and prismatic only
  JointFriction friction;  // applies to each velocity coordinate of the joint
};

// Appends a body and its joint; returns its index. Throws std::invalid_argument if the parent is
// not an earlier body, a 1-DOF joint's axis is zero, or a limit is set on a joint that is not
// 1-DOF (programming errors; URDF errors are reported by the loader with source locations before
// this is called).
int add_body(Model& model, const BodySpec& spec);

}  // namespace dyson::dynamics
