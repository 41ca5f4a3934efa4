// Which (q, v) the world kinematics in a Data were last computed at, so that evaluations at one
// state share one kinematics pass: a step's commit and the next step's first evaluation, or a
// sensor read and the dynamics of the same RK stage. The reuse is exact: the skipped pass would
// have given the same bits, so results do not depend on whether the cache hit.
#pragma once

#include <cstring>

#include <Eigen/Core>

namespace dyson::dynamics {

class KinematicsCache {
 public:
  KinematicsCache(int nq, int nv) : q_(Eigen::VectorXd::Zero(nq)), v_(Eigen::VectorXd::Zero(nv)) {}

  // True when remember() was last called with exactly these q and v (bit for bit) and nothing
  // forgot since. Sizes must be the model's.
  bool holds(const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& v) const {
    return valid_ && same(q, q_) && same(v, v_);
  }
  // After computing the kinematics at (q, v). Same-size copies: allocates nothing.
  void remember(const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& v) {
    q_ = q;
    v_ = v;
    valid_ = true;
  }
  // After anything else wrote the kinematics.
  void forget() { valid_ = false; }

 private:
  static bool same(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::VectorXd& b) {
    // An empty vector's data() may be null, which memcmp must not be given even for 0 bytes.
    return a.size() == b.size() &&
           (a.size() == 0 || std::memcmp(a.data(), b.data(),
                                         sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
  }
  Eigen::VectorXd q_, v_;
  bool valid_ = false;
};

}  // namespace dyson::dynamics
