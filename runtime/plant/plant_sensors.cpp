#include "runtime/plant/plant_sensors.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "runtime/run_error.hpp"

namespace dyson::runtime::plant {

namespace {

bool is_contact_measurement(Measurement m) {
  return (m >= Measurement::link_contact && m <= Measurement::link_fz) ||
         (m >= Measurement::point_contact && m <= Measurement::point_fz);
}

int find_contact_point(const dynamics::ContactModel& contacts, const std::string& name) {
  const auto& points = contacts.points();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The contact force on the point, world coordinates.
Eigen::Vector3d point_force(const dynamics::ContactOutput::Point& p) {
  return p.normal_force * p.normal + p.planar_force;
}

// The rotation vector (axis times angle, |angle| <= pi) of a unit quaternion (w, x, y, z).
Eigen::Vector3d rotation_vector(const double* wxyz) {
  double w = wxyz[0];
  Eigen::Vector3d xyz(wxyz[1], wxyz[2], wxyz[3]);
  if (w < 0.0) {  // q and -q are the same rotation; take the shorter way round
    w = -w;
    xyz = -xyz;
  }
  const double s = xyz.norm();
  if (s < 1e-12) return 2.0 * xyz / std::max(w, 1e-300);  // angle ~ 2 s / w
  return xyz * (2.0 * std::atan2(s, w) / s);
}

// The terrain at the world point p of a link whose orientation is world_R_link, by `k`: 0 the
// height of p above the terrain, 1 and 2 the ascent angle along world x and y, 3 along the
// heading (yaw) of the link's x axis. Links and probes list these four in this order.
double terrain_under(int k, const dynamics::Terrain& terrain, const Eigen::Vector3d& p,
                     const Eigen::Matrix3d& world_R_link) {
  switch (k) {
    case 0: return p.z() - terrain.height(p.x(), p.y());
    case 1: return terrain.slope_along(p.x(), p.y(), Eigen::Vector2d::UnitX());
    case 2: return terrain.slope_along(p.x(), p.y(), Eigen::Vector2d::UnitY());
    default: {
      const double yaw = std::atan2(world_R_link(1, 0), world_R_link(0, 0));
      return terrain.slope_along(p.x(), p.y(), {std::cos(yaw), std::sin(yaw)});
    }
  }
}

}  // namespace

PlantSensors::PlantSensors(const dynamics::Model& model, const dynamics::ContactModel& contacts,
                           std::span<const MeasurementRequest> requests,
                           const std::string& plant_name) {
  for (const MeasurementRequest& request : requests) {
    const std::string target = request.target;
    Sensor sensor{Measurement::link_x, -1, 0, 0};
    bool found = false;
    if (const int j = model.find_joint(target);
        j >= 0 &&
        model.bodies[static_cast<std::size_t>(j)].joint.type == dynamics::JointType::spherical) {
      if (const auto* m = find_measurement(MeasuredOn::spherical_joint, request.quantity)) {
        sensor = {m->id, j, 0, 0};
        found = true;
      }
    }
    if (const int b = model.find_body(target); !found && b >= 0) {
      if (const auto* m = find_measurement(MeasuredOn::link, request.quantity)) {
        sensor = {m->id, b, static_cast<int>(point_lists_.size()), 0};
        const auto& points = contacts.points();
        for (std::size_t i = 0; i < points.size(); ++i) {
          if (points[i].body == b) {
            point_lists_.push_back(static_cast<int>(i));
            ++sensor.num_points;
          }
        }
        found = true;
      }
    }
    if (const int p = find_contact_point(contacts, target); !found && p >= 0) {
      if (const auto* m = find_measurement(MeasuredOn::contact_point, request.quantity)) {
        sensor = {m->id, p, 0, 0};
        found = true;
      }
    }
    for (std::size_t p = 0; !found && p < model.probes.size(); ++p) {
      if (model.probes[p].name != target) continue;
      if (const auto* m = find_measurement(MeasuredOn::probe, request.quantity)) {
        sensor = {m->id, static_cast<int>(p), 0, 0};
        found = true;
      }
    }
    if (!found) {
      throw RunError(
          fmt::format("plant '{}': the model has no link, contact point, ball joint or probe '{}' "
                      "with a sensor "
                      "'{}'; rebuild the simulator from its DND file",
                      plant_name, target, request.quantity));
    }
    needs_contacts_ |= is_contact_measurement(sensor.what);
    sensors_.push_back(sensor);
  }
}

void PlantSensors::measure(const dynamics::Model& model, const dynamics::Terrain& terrain,
                           const dynamics::Data& data, const dynamics::ContactOutput& contact,
                           const double* q, double* out) const {
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const Sensor& s = sensors_[k];
    const auto b = static_cast<std::size_t>(s.index);
    double value = 0.0;
    if (s.what >= Measurement::probe_x) {
      const dynamics::ContactPoint& probe = model.probes[b];
      const dynamics::Pose& pose = data.oMi[static_cast<std::size_t>(probe.body)];
      const Eigen::Vector3d p = pose.act(probe.point);
      const int which = static_cast<int>(s.what) - static_cast<int>(Measurement::probe_x);
      value = which < 3 ? p[which] : terrain_under(which - 3, terrain, p, pose.rotation);
    } else if (s.what >= Measurement::link_x && s.what <= Measurement::link_slope_forward) {
      const dynamics::Pose& pose = data.oMi[b];
      const Eigen::Vector3d& p = pose.translation;
      const Eigen::Matrix3d& R = pose.rotation;  // world_R_link
      switch (s.what) {
        case Measurement::link_x: value = p.x(); break;
        case Measurement::link_y: value = p.y(); break;
        case Measurement::link_z: value = p.z(); break;
        case Measurement::link_vx:
        case Measurement::link_vy:
        case Measurement::link_vz: {
          // data.v is [omega; v_origin] in link coordinates (RBDA table 5.1).
          const Eigen::Vector3d v = R * data.v[b].tail<3>();
          value = v[static_cast<int>(s.what) - static_cast<int>(Measurement::link_vx)];
          break;
        }
        case Measurement::link_roll: value = std::atan2(R(2, 1), R(2, 2)); break;
        case Measurement::link_pitch: value = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)); break;
        case Measurement::link_yaw: value = std::atan2(R(1, 0), R(0, 0)); break;
        case Measurement::link_wx:
        case Measurement::link_wy:
        case Measurement::link_wz: {
          const Eigen::Vector3d w = R * data.v[b].head<3>();
          value = w[static_cast<int>(s.what) - static_cast<int>(Measurement::link_wx)];
          break;
        }
        default:  // height, slope_x, slope_y, slope_forward
          value = terrain_under(
              static_cast<int>(s.what) - static_cast<int>(Measurement::link_height), terrain, p, R);
          break;
      }
    } else if (s.what >= Measurement::link_contact && s.what <= Measurement::link_fz) {
      Eigen::Vector3d force = Eigen::Vector3d::Zero();
      bool touching = false;
      for (int i = s.first_point; i < s.first_point + s.num_points; ++i) {
        const auto& point = contact.points[static_cast<std::size_t>(point_lists_[i])];
        touching |= point.in_contact;
        force += point_force(point);
      }
      value = s.what == Measurement::link_contact
                  ? (touching ? 1.0 : 0.0)
                  : force[static_cast<int>(s.what) - static_cast<int>(Measurement::link_fx)];
    } else if (s.what >= Measurement::point_contact && s.what <= Measurement::point_fz) {
      const auto& point = contact.points[b];
      value = s.what == Measurement::point_contact
                  ? (point.in_contact ? 1.0 : 0.0)
                  : point_force(
                        point)[static_cast<int>(s.what) - static_cast<int>(Measurement::point_fx)];
    } else {  // a ball joint's rotation vector
      const Eigen::Vector3d r = rotation_vector(q + model.joint_q_index[b]);
      value = r[static_cast<int>(s.what) - static_cast<int>(Measurement::joint_angle_x)];
    }
    out[k] = value;
  }
}

}  // namespace dyson::runtime::plant
