// Builds a Model from URDF text. urdfdom stays behind this seam: no urdf:: type leaks out.
//
// What is loaded:
//  * The root link is welded to the world (a floating base comes later); its inertia is ignored.
//  * revolute, continuous (a revolute joint without limits) and prismatic joints become bodies;
//    a fixed joint welds its child link to the parent body: the child's inertia is merged into the
//    parent body and the child's own children hang off the parent body with composed placements.
//    floating, planar and unknown joints are rejected.
//  * Joint origin xyz/rpy -> X_tree, joint axis (normalised; zero rejected), <dynamics damping,
//    friction> -> Model::joint_damping / joint_friction, link <inertial> (the inertia tensor is
//    given at the COM in the inertial frame and rotated into the link frame).
//
// Joint (== body) order, which the compiler and the runtime rely on to agree on indices:
// depth-first pre-order from the root link, visiting the child joints of each link sorted by
// joint name (std::string's byte-wise <). A fixed joint's subtree is visited in place, at the
// position of the fixed joint in that order.
//
// Errors (malformed XML, unsupported joint type, zero axis, negative mass, a moving link whose
// rotational inertia is not positive definite, non-finite numbers, a joint whose articulated
// inertia is singular at q = 0 because what it moves has no inertia along it) throw ModelError
// whose message is "<source_name>: error: joint 'name': ..." or "... link 'name': ...".
#pragma once

#include <filesystem>
#include <string_view>

#include "dynamics/model.hpp"
#include "dynamics/model_error.hpp"

namespace dyson::dynamics {

Model load_urdf(std::string_view urdf_text, std::string_view source_name);
// Reads the file and calls load_urdf with the path as the source name.
Model load_urdf_file(const std::filesystem::path& path);

}  // namespace dyson::dynamics
