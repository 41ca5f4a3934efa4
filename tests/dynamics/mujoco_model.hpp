// A second engine for the dynamics cross-checks and benchmarks: a dyson::dynamics::Model written
// out as MJCF, loaded into MuJoCo, with its states mapped both ways.
//
// The MJCF has no geoms and no contacts (<flag contact="disable" constraint="disable"/>), zero
// damping, armature and friction loss, and the model's gravity, so that mj_forward's qacc is the
// unconstrained forward dynamics M^{-1} (qfrc_applied - qfrc_bias) that dyson's aba computes.
// The generalised force tau goes into mjData::qfrc_applied.
//
// Coordinates: each dyson body becomes one MuJoCo body whose frame is dyson's body frame at q = 0
// (pos/quat from X_tree), carrying one joint at its origin. MuJoCo numbers bodies depth-first in
// XML order while dyson only promises parent < child, so the joints' qpos/qvel addresses are
// looked up per body rather than assumed equal.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/model.hpp"

struct mjModel_;
struct mjData_;

namespace dyson::dynamics::testing {

// MJCF text equivalent to `model` (see the file comment). Throws std::invalid_argument for a joint
// type the generator does not know.
std::string to_mjcf(const Model& model);

// A loaded MuJoCo copy of a dyson Model. Owns its mjModel and mjData.
class MujocoModel {
 public:
  // Generates the MJCF, loads it from a MuJoCo virtual file system; throws std::runtime_error with
  // MuJoCo's message if it does not load.
  explicit MujocoModel(const Model& model);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  mjModel_* model() const { return m_; }
  mjData_* data() const { return d_; }
  const std::string& mjcf() const { return mjcf_; }

  // Writes dyson's (q, v, tau) into qpos, qvel and qfrc_applied.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& tau);
  // MuJoCo's qacc in dyson's velocity coordinates (after mj_forward). Needs set_state's q and v
  // (a floating base's accelerations differ between the two conventions by velocity terms).
  Eigen::VectorXd qdd() const;
  // MuJoCo's joint-space inertia (mj_fullM) in dyson's velocity coordinates (after mj_forward or
  // mj_crb), transformed into dyson's velocity coordinates at set_state's q.
  Eigen::MatrixXd mass_matrix() const;

 private:
  const Model& dyson_;
  std::string mjcf_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::vector<int> qpos_address_;  // per dyson joint: its first qpos / qvel index in MuJoCo
  std::vector<int> dof_address_;
  // For the last state set: qvel = T v (per joint: identity, or for a floating base the reordering
  // [angular; linear] -> [linear; angular] with the linear part rotated into the world), and
  // dT/dt v, the velocity term by which MuJoCo's free-joint accelerations differ from dyson's.
  Eigen::MatrixXd T_;
  Eigen::VectorXd Tdot_v_;
};

}  // namespace dyson::dynamics::testing
