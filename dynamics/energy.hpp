// Mechanical energy and momentum of the model, for conservation tests and diagnostics.
#pragma once

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// T = sum_i 1/2 v_i^T I_i v_i; equals 1/2 v^T M(q) v.
double kinetic_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v);
// V = -sum_i m_i g . c_i (world COM positions), zero at height z = 0 for g along -z.
double potential_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// The total spatial momentum h = sum_i X_i^* (I_i v_i) in WORLD coordinates about the world origin:
// [angular momentum; linear momentum] (RBDA sec. 2.13). Conserved by a free-floating model
// without gravity or external forces.
Force spatial_momentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace dyson::dynamics
