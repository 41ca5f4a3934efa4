// What a body looks like: the shapes of the URDF's <visual> elements, placed in the frame of the
// body they move with. The dynamics never reads them; recordings and viewers do
// (runtime/recording, docs/recording.md). A link welded to its parent by a fixed joint moves with
// the parent's body, so its visuals are placed there with the composed placement, as its inertia
// and contact points are.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dyson::dynamics {

struct VisualGeometry {
  enum class Type { box, cylinder, sphere, capsule, mesh };
  Type type = Type::box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents x y z
  double radius = 0.0;                             // cylinder, sphere, capsule
  double length =
      0.0;  // cylinder and capsule: along the shape's z axis (a capsule's straight part)
  std::string mesh_filename;  // mesh: as the URDF wrote it (relative, file:// or package://)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // mesh
};

struct Visual {
  int body = -1;     // the body it moves with; -1: welded to the world
  std::string link;  // the URDF link it belongs to
  // Placement in the body's frame: x_body = rotation * x_visual + position.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  VisualGeometry geometry;
  Eigen::Vector4d color{0.7, 0.7, 0.72, 1.0};  // RGBA in 0..1
  bool has_color = false;                      // the URDF gave a material colour
};

}  // namespace dyson::dynamics
