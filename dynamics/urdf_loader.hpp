// Builds a Model from URDF text. urdfdom stays behind this seam: no urdf:: type leaks out.
//
// What is loaded:
//  * The root link is welded to the world and its inertia ignored, unless <dyson:base
//    type="floating"/> makes it body 0 on a floating joint named after the root link (with its
//    own inertia).
//  * revolute, continuous (a revolute joint without limits) and prismatic joints become bodies;
//    a fixed joint welds its child link to the parent body: the child's inertia is merged into the
//    parent body and the child's own children hang off the parent body with composed placements.
//    a fixed joint named in <dyson:joint type="spherical"/> becomes a ball joint instead.
//    floating (inside the tree), planar and unknown joints are rejected.
//  * Joint origin xyz/rpy -> X_tree, joint axis (normalised; zero rejected), link <inertial> (the
//    inertia tensor is given at the COM in the inertial frame and rotated into the link frame).
//  * Joint::friction from <dynamics damping friction>, overridden by <dyson:friction>; Joint::limit
//    from <limit lower upper> with default stiffness 1000 and damping 10, overridden by
//    <dyson:limit>; Model::contact_points from <dyson:contact> (moved into body coordinates).
//    The extension is documented in docs/dynamics.md and parsed by urdf_extension.hpp.
//
// Joint (== body) order, which the compiler and the runtime rely on to agree on indices:
// depth-first pre-order from the root link, visiting the child joints of each link sorted by
// joint name (std::string's byte-wise <). A fixed joint's subtree is visited in place, at the
// position of the fixed joint in that order.
//
// Errors (malformed XML, unsupported joint type, zero axis, negative mass, a moving link whose
// rotational inertia is not positive definite, non-finite numbers, a joint whose articulated
// inertia is singular at the neutral configuration because what it moves has no inertia along
// it) throw ModelError whose message is "<source_name>: error: joint 'name': ..." or "... link
// 'name': ...". Extension errors read "<source_name>:<line>: error: <dyson:element>: ...".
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
