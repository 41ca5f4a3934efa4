// The plant's measured sensors: quantities of a robot model that are not plain joint
// coordinates (a link's pose and velocity, the ground under it, contact state and forces, a
// ball joint's angles). DND reads them as `plant.<target>.<quantity>` (docs/language.md, "The
// plant"); the compiler checks the names against the table below, the generated code lists what
// it reads in its PlantDescription, and the runtime computes exactly those before each
// `evaluate()`. Light on purpose: generated code includes it through runtime/network.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace dyson::runtime::plant {

// What a measurement is taken on: a link (a body of the model), a named contact point, a
// spherical (ball) joint, or a terrain probe (the URDF extension's <dyson:probe>: a named point
// on a link that senses the ground under it, such as the thesis' "slope just in front").
enum class MeasuredOn : std::uint8_t { link, contact_point, spherical_joint, probe };

enum class Measurement : std::uint8_t {
  // A link's frame origin and orientation, world coordinates.
  link_x,
  link_y,
  link_z,  // position, m
  link_vx,
  link_vy,
  link_vz,  // velocity of the origin, m/s
  link_roll,
  link_pitch,
  link_yaw,  // Z-Y-X Euler angles of world_R_link, rad
  link_wx,
  link_wy,
  link_wz,      // angular velocity, rad/s
  link_height,  // z above the terrain under the origin, m
  link_slope_x,
  link_slope_y,
  link_slope_forward,  // terrain ascent angle under the origin, rad
  link_contact,        // any of the link's contact points touches
  link_fx,
  link_fy,
  link_fz,  // sum of its contact forces, world, N
  // A contact point of the URDF extension.
  point_contact,  // inside the terrain
  point_fx,
  point_fy,
  point_fz,  // its contact force, world, N
  // A ball joint: the rotation vector (axis times angle) of parent_R_child, rad.
  joint_angle_x,
  joint_angle_y,
  joint_angle_z,
  // A terrain probe: the point's world position and the terrain under it (slope_forward along
  // the heading of its link).
  probe_x,
  probe_y,
  probe_z,
  probe_height,
  probe_slope_x,
  probe_slope_y,
  probe_slope_forward,
};

struct MeasurementInfo {
  Measurement id;
  MeasuredOn on;
  const char* quantity;  // the DND name: `x`, `slope_forward`, `contact`, `angle_x`
  bool boolean;          // read as bool in DND (the value is 0 or 1)
  const char* meaning;   // for docs and messages
};

// Every measurement, in enum order.
std::span<const MeasurementInfo> measurement_table();
// The entry for `quantity` on a target of kind `on`, or nullptr.
const MeasurementInfo* find_measurement(MeasuredOn on, std::string_view quantity);

// One measurement the network reads: the generated code lists them in its PlantDescription, and
// PlantIO::measurements holds their values in that order.
struct MeasurementRequest {
  const char* target;    // link, contact point or joint name, as in the model
  const char* quantity;  // MeasurementInfo::quantity
};

}  // namespace dyson::runtime::plant
