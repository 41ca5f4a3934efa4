// Forward dynamics by Featherstone's articulated-body algorithm (RBDA section 7.3, table 7.1),
// O(n) in the number of bodies.
#pragma once

#include <Eigen/Core>

#include "dynamics/data.hpp"
#include "dynamics/model.hpp"

namespace dyson::dynamics {

// qdd = FD(q, v, tau) for the model under model.gravity, written to data.qdd (size nv).
// tau is the generalised joint force; joint damping and friction are NOT applied here (the caller
// adds them to tau). data.f_ext (external forces on the bodies, body coordinates) is honoured:
// pA_i = v_i x* I_i v_i - f_ext_i (table 7.1). Preconditions: q.size() == nq, v.size() == nv,
// tau.size() == nv, else std::invalid_argument. Allocates nothing. Also leaves data.oMi, oS, ov
// (world_kinematics(q, v)), D, Dinv, u and the world-coordinate oc, oa, oIA, opA, oU set; the
// body-coordinate data.v is forward_kinematics(q, v)'s and is not touched.
void aba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
         const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& tau);

// The same, for a caller that has just run world_kinematics(model, data, q, v) (or
// forward_kinematics(q, v)) at this state (the step does, for the contact forces): data.oMi, oS
// and ov are reused, not recomputed.
// Preconditions: that call came first with the same q and v; v.size() == nv, tau.size() == nv.
void aba_after_kinematics(const Model& model, Data& data,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Ref<const Eigen::VectorXd>& tau);

}  // namespace dyson::dynamics
