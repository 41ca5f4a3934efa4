// The joint-space inertia matrix by the composite-rigid-body algorithm (RBDA sec. 6.2, table 6.2).
#pragma once

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// M(q), symmetric positive definite, written to data.M (nv x nv, both triangles filled).
// q has size nq, else std::invalid_argument. Allocates nothing.
void crba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace dyson::dynamics
