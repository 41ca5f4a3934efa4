#include "dynamics/data.hpp"

namespace dyson::dynamics {

Data::Data(const Model& model)
    : Xup(model.bodies.size()),
      S(model.bodies.size()),
      S_offset(model.bodies.size(), -1),
      oMi(model.bodies.size()),
      v(model.bodies.size(), Motion::Zero()),
      oS(model.bodies.size()),
      ov(model.bodies.size(), Motion::Zero()),
      a(model.bodies.size(), Motion::Zero()),
      f_ext(model.bodies.size(), Force::Zero()),
      oc(model.bodies.size(), Motion::Zero()),
      oa(model.bodies.size(), Motion::Zero()),
      oIA(model.bodies.size(), Matrix6d::Zero()),
      opA(model.bodies.size(), Force::Zero()),
      oU(model.bodies.size()),
      D(model.bodies.size()),
      Dinv(model.bodies.size()),
      u(model.bodies.size()),
      f(model.bodies.size(), Force::Zero()),
      Ic(model.bodies.size(), Matrix6d::Zero()),
      F(model.bodies.size()),
      qdd(Eigen::VectorXd::Zero(model.nv)),
      tau(Eigen::VectorXd::Zero(model.nv)),
      M(Eigen::MatrixXd::Zero(model.nv, model.nv)) {
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    const int nv = model.bodies[i].joint.nv;
    motion_subspace(model.bodies[i].joint, S[i]);  // constant in child coordinates (joint.hpp)
    for (int row = 0; row + nv <= 6 && S_offset[i] < 0; ++row) {
      JointSubspace block = JointSubspace::Zero(6, nv);
      block.middleRows(row, nv).setIdentity();
      if (S[i] == block) S_offset[i] = row;
    }
    oS[i].setZero(6, nv);
    oU[i].setZero(6, nv);
    F[i].setZero(6, nv);
    D[i].setZero(nv, nv);
    Dinv[i].setZero(nv, nv);
    u[i].setZero(nv);
  }
}

}  // namespace dyson::dynamics
