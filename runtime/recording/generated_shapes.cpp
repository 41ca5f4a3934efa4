#include "runtime/recording/generated_shapes.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace dyson::runtime::recording {
namespace {

// Bones and boxes in the same neutral grey-blue, lighter than URDF defaults: they are guesses.
const Eigen::Vector4d kBoneColor{0.55, 0.62, 0.72, 1.0};
const Eigen::Vector4d kInertiaColor{0.62, 0.68, 0.78, 0.85};

dynamics::Visual bone(const dynamics::Model& model, int body, const Eigen::Vector3d& to) {
  dynamics::Visual shape;
  shape.body = body;
  shape.link = model.bodies[body].name;
  const double length = to.norm();
  shape.position = 0.5 * to;
  // The capsule's axis is its z: turn z onto the bone.
  shape.rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), to / length);
  shape.geometry.type = dynamics::VisualGeometry::Type::capsule;
  shape.geometry.radius = std::clamp(0.08 * length, 0.006, 0.04);
  shape.geometry.length = length;
  shape.color = kBoneColor;
  return shape;
}

}  // namespace

std::vector<dynamics::Visual> generated_shapes(const dynamics::Model& model, int body) {
  std::vector<dynamics::Visual> shapes;
  double longest_bone = 0.0;
  for (int child = body + 1; child < model.num_bodies(); ++child) {
    if (model.bodies[child].parent != body) continue;
    // X_tree is child_X_parent: its r is the child joint's origin in this body's frame.
    const Eigen::Vector3d to = model.bodies[child].X_tree.r;
    if (to.norm() < 1e-6) continue;
    shapes.push_back(bone(model, body, to));
    longest_bone = std::max(longest_bone, to.norm());
  }
  const dynamics::SpatialInertia& inertia = model.bodies[body].inertia;
  if (inertia.mass > 0.0) {
    // A uniform box of mass m has I_x = m (b^2 + c^2) / 12 and so on: solve for the edges.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia.inertia_com);
    const Eigen::Vector3d I = principal.eigenvalues();
    const double total = I.sum();
    Eigen::Vector3d edges;
    for (int k = 0; k < 3; ++k) {
      edges[k] = std::sqrt(std::max(0.0, 6.0 * (total - 2.0 * I[k]) / inertia.mass));
    }
    // A point mass or a thin rod still shows: at least a tenth of its largest edge, and 1 cm.
    const double floor = std::max(0.01, 0.1 * std::max(edges.maxCoeff(), longest_bone));
    edges = edges.cwiseMax(floor);
    dynamics::Visual box;
    box.body = body;
    box.link = model.bodies[body].name;
    box.position = inertia.com;
    Eigen::Matrix3d axes = principal.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    box.rotation = Eigen::Quaterniond(axes).normalized();
    box.geometry.type = dynamics::VisualGeometry::Type::box;
    box.geometry.size = edges;
    box.color = kInertiaColor;
    shapes.push_back(box);
  }
  return shapes;
}

}  // namespace dyson::runtime::recording
