// A body's world pose as a recording frame stores it (docs/recording.md): position x y z, then
// the rotation as a quaternion x y z w, in floats. Shared by the plant's frames and the models
// drawn from signals.
#pragma once

#include <Eigen/Geometry>

#include "dynamics/data.hpp"

namespace dyson::runtime::recording {

// The poses data.oMi of `bodies` bodies, 7 floats each, into `out`. Allocates nothing.
inline void write_pose_floats(const dynamics::Data& data, int bodies, float* out) {
  for (int i = 0; i < bodies; ++i) {
    const dynamics::Pose& pose = data.oMi[i];
    const Eigen::Quaterniond rotation(pose.rotation);
    const double values[7] = {pose.translation.x(), pose.translation.y(), pose.translation.z(),
                              rotation.x(),         rotation.y(),         rotation.z(),
                              rotation.w()};
    for (int k = 0; k < 7; ++k) out[7 * i + k] = static_cast<float>(values[k]);
  }
}

}  // namespace dyson::runtime::recording
