#include "runtime/plant/plant_measurement.hpp"

#include <array>

namespace dyson::runtime::plant {

namespace {

using M = Measurement;
using On = MeasuredOn;

constexpr std::array kTable{
    MeasurementInfo{M::link_x, On::link, "x", false, "position x of the link origin, world, m"},
    MeasurementInfo{M::link_y, On::link, "y", false, "position y of the link origin, world, m"},
    MeasurementInfo{M::link_z, On::link, "z", false, "position z of the link origin, world, m"},
    MeasurementInfo{M::link_vx, On::link, "vx", false, "velocity x of the link origin, m/s"},
    MeasurementInfo{M::link_vy, On::link, "vy", false, "velocity y of the link origin, m/s"},
    MeasurementInfo{M::link_vz, On::link, "vz", false, "velocity z of the link origin, m/s"},
    MeasurementInfo{M::link_roll, On::link, "roll", false, "Z-Y-X Euler roll, rad"},
    MeasurementInfo{M::link_pitch, On::link, "pitch", false, "Z-Y-X Euler pitch, rad"},
    MeasurementInfo{M::link_yaw, On::link, "yaw", false, "Z-Y-X Euler yaw (heading), rad"},
    MeasurementInfo{M::link_wx, On::link, "wx", false, "angular velocity x, world, rad/s"},
    MeasurementInfo{M::link_wy, On::link, "wy", false, "angular velocity y, world, rad/s"},
    MeasurementInfo{M::link_wz, On::link, "wz", false, "angular velocity z, world, rad/s"},
    MeasurementInfo{M::link_height, On::link, "height", false,
                    "height of the origin above the terrain under it, m"},
    MeasurementInfo{M::link_slope_x, On::link, "slope_x", false,
                    "terrain ascent angle along world x under the origin, rad"},
    MeasurementInfo{M::link_slope_y, On::link, "slope_y", false,
                    "terrain ascent angle along world y under the origin, rad"},
    MeasurementInfo{M::link_slope_forward, On::link, "slope_forward", false,
                    "terrain ascent angle along the link's heading under the origin, rad"},
    MeasurementInfo{M::link_contact, On::link, "contact", true,
                    "true while any contact point of the link is inside the terrain"},
    MeasurementInfo{M::link_fx, On::link, "fx", false, "total contact force x on the link, N"},
    MeasurementInfo{M::link_fy, On::link, "fy", false, "total contact force y on the link, N"},
    MeasurementInfo{M::link_fz, On::link, "fz", false, "total contact force z on the link, N"},
    MeasurementInfo{M::point_contact, On::contact_point, "contact", true,
                    "true while the point is inside the terrain"},
    MeasurementInfo{M::point_fx, On::contact_point, "fx", false, "contact force x, world, N"},
    MeasurementInfo{M::point_fy, On::contact_point, "fy", false, "contact force y, world, N"},
    MeasurementInfo{M::point_fz, On::contact_point, "fz", false, "contact force z, world, N"},
    MeasurementInfo{M::joint_angle_x, On::spherical_joint, "angle_x", false,
                    "rotation vector x of the joint, rad"},
    MeasurementInfo{M::joint_angle_y, On::spherical_joint, "angle_y", false,
                    "rotation vector y of the joint, rad"},
    MeasurementInfo{M::joint_angle_z, On::spherical_joint, "angle_z", false,
                    "rotation vector z of the joint, rad"},
    MeasurementInfo{M::probe_x, On::probe, "x", false, "position x of the probe, world, m"},
    MeasurementInfo{M::probe_y, On::probe, "y", false, "position y of the probe, world, m"},
    MeasurementInfo{M::probe_z, On::probe, "z", false, "position z of the probe, world, m"},
    MeasurementInfo{M::probe_height, On::probe, "height", false,
                    "height of the probe above the terrain under it, m"},
    MeasurementInfo{M::probe_slope_x, On::probe, "slope_x", false,
                    "terrain ascent angle along world x under the probe, rad"},
    MeasurementInfo{M::probe_slope_y, On::probe, "slope_y", false,
                    "terrain ascent angle along world y under the probe, rad"},
    MeasurementInfo{M::probe_slope_forward, On::probe, "slope_forward", false,
                    "terrain ascent angle under the probe along its link's heading, rad"},
};

constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < kTable.size(); ++i) {
    if (static_cast<std::size_t>(kTable[i].id) != i) return false;
  }
  return true;
}
static_assert(in_enum_order(), "measurement_table() is indexed by Measurement");

}  // namespace

std::span<const MeasurementInfo> measurement_table() {
  return kTable;
}

const MeasurementInfo* find_measurement(MeasuredOn on, std::string_view quantity) {
  for (const auto& m : kTable) {
    if (m.on == on && quantity == m.quantity) return &m;
  }
  return nullptr;
}

}  // namespace dyson::runtime::plant
