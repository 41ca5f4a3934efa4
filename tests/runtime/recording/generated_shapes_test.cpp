// The shapes drawn for a body without <visual>: bones to its child joints, and the uniform box
// whose inertia is the body's.
#include "runtime/recording/generated_shapes.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "dynamics/urdf_loader.hpp"

namespace dyson::runtime::recording {
namespace {

using dynamics::VisualGeometry;

// A box of mass m and edges a, b, c has I = m/12 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2); the
// generated box of such a body, turned by 90 degrees about z, is that box, so turned.
TEST(GeneratedShapes, InertiaBoxHasTheBodysInertia) {
  const double m = 2.0, a = 0.4, b = 0.2, c = 0.1;
  const auto I = [&](double u, double v) {
    std::ostringstream text;
    text.precision(17);
    text << m / 12.0 * (u * u + v * v);
    return text.str();
  };
  const dynamics::Model model = dynamics::load_urdf(
      "<robot name='r'><link name='base'/><link name='box'><inertial><origin xyz='0 0 -0.3' "
      "rpy='0 0 1.5707963267948966'/><mass value='2'/><inertia ixx='" +
          I(b, c) + "' ixy='0' ixz='0' iyy='" + I(a, c) + "' iyz='0' izz='" + I(a, b) +
          "'/></inertial></link><joint name='j' type='continuous'><parent link='base'/><child "
          "link='box'/><axis xyz='0 1 0'/></joint></robot>",
      "box.urdf");
  const auto shapes = generated_shapes(model, 0);
  ASSERT_EQ(shapes.size(), 1u);  // no children: no bones
  const dynamics::Visual& box = shapes[0];
  EXPECT_EQ(box.geometry.type, VisualGeometry::Type::box);
  EXPECT_TRUE(box.position.isApprox(Eigen::Vector3d(0, 0, -0.3), 1e-12));
  // In the body's frame the box's long edge a lies along y (the inertial frame is turned).
  const Eigen::Matrix3d R = box.rotation.toRotationMatrix();
  const Eigen::Vector3d extent = (R * box.geometry.size.asDiagonal() * R.transpose())
                                     .cwiseAbs()
                                     .rowwise()
                                     .sum();  // the edges as seen along x, y, z of the body
  EXPECT_NEAR(extent.x(), b, 1e-9);
  EXPECT_NEAR(extent.y(), a, 1e-9);
  EXPECT_NEAR(extent.z(), c, 1e-9);
}

// A body with a child joint gets a capsule from its origin to that joint.
TEST(GeneratedShapes, BonesReachTheChildJoints) {
  const std::string inertial =
      "<inertial><mass value='1'/><inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' "
      "izz='0.01'/></inertial>";
  const dynamics::Model model = dynamics::load_urdf(
      "<robot name='r'><link name='base'/><link name='upper'>" + inertial +
          "</link><link name='lower'>" + inertial +
          "</link><joint name='hip' type='continuous'><parent link='base'/><child "
          "link='upper'/><axis xyz='0 1 0'/></joint><joint name='knee' "
          "type='continuous'><parent link='upper'/><child link='lower'/><origin xyz='0 0 "
          "-0.5'/><axis xyz='0 1 0'/></joint></robot>",
      "leg.urdf");
  const auto shapes = generated_shapes(model, 0);
  ASSERT_EQ(shapes.size(), 2u);
  const dynamics::Visual& bone = shapes[0];
  EXPECT_EQ(bone.geometry.type, VisualGeometry::Type::capsule);
  EXPECT_DOUBLE_EQ(bone.geometry.length, 0.5);
  EXPECT_TRUE(bone.position.isApprox(Eigen::Vector3d(0, 0, -0.25), 1e-12));
  // The capsule's axis (its z) points along the bone.
  EXPECT_TRUE(
      (bone.rotation * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

}  // namespace
}  // namespace dyson::runtime::recording
