// Shapes for a body that has no <visual>, so that any URDF shows something: the body's "bones"
// (a capsule from its origin to each child joint) and a box of its inertia's size (the uniform
// box with the same principal moments, about its centre of mass, along its principal axes).
#pragma once

#include <vector>

#include "dynamics/model.hpp"

namespace dyson::runtime::recording {

// The shapes of body `body` (marked with link = the body's name); empty for a body with neither
// children nor mass.
std::vector<dynamics::Visual> generated_shapes(const dynamics::Model& model, int body);

}  // namespace dyson::runtime::recording
