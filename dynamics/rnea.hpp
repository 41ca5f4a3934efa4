// Inverse dynamics by the recursive Newton-Euler algorithm (RBDA section 5.3, table 5.1).
#pragma once

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// tau = ID(q, v, qdd) under model.gravity, written to data.tau (size nv). Joint damping and
// friction are not included. data.f_ext (external forces on the bodies, body coordinates) is
// honoured: f_i = I_i a_i + v_i x* I_i v_i - f_ext_i (table 5.1), so that
// rnea(q, v, aba(q, v, tau)) == tau with the same f_ext. Sizes: q nq, v nv, qdd nv, else
// std::invalid_argument. Allocates nothing. rnea(q, v, 0) is the bias force C(q, v) + g(q).
void rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& qdd);

}  // namespace dyson::dynamics
