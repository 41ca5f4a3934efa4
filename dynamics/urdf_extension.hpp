// Dyson's URDF extension: the elements in the "urn:dyson:urdf:1" XML namespace that give what URDF
// lacks (a floating base, ball joints, spring-damper joint limits, joint friction, contact points).
// See docs/dynamics.md for the contract. urdfdom ignores these elements, so they are read from the
// same text with tinyxml2, which stays behind this seam. The loader (urdf_loader.cpp) checks the
// names against the robot tree and applies them.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics/model.hpp"

namespace dyson::dynamics {

// The namespace URI the extension's elements must be declared in (xmlns:dyson="urn:dyson:urdf:1").
inline constexpr std::string_view kUrdfExtensionNamespace = "urn:dyson:urdf:1";

// Each element as written, with its source line (for error messages). Optional fields were absent.
struct UrdfExtension {
  struct BallJoint {  // <dyson:joint name type="spherical"/>
    std::string joint;
    int line = 0;
  };
  struct Limit {  // <dyson:limit joint lower upper stiffness damping/>
    std::string joint;
    std::optional<double> lower, upper, stiffness, damping;
    int line = 0;
  };
  struct Friction {  // <dyson:friction joint viscous coulomb/>
    std::string joint;
    std::optional<double> viscous, coulomb;
    int line = 0;
  };
  struct Contact {  // <dyson:contact name link xyz/>, and <dyson:probe name link xyz/>
    std::string name, link;
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // link coordinates
    int line = 0;
  };

  BaseType base = BaseType::fixed;  // <dyson:base type/>
  int base_line = 0;
  std::vector<BallJoint> ball_joints;
  std::vector<Limit> limits;
  std::vector<Friction> frictions;
  std::vector<Contact> contacts;
  std::vector<Contact> probes;  // points that sense the terrain under them, never touching it
};

// Reads the extension elements of `urdf_text`. Syntax errors (an undeclared or unknown-version
// namespace, an unknown element or attribute in the namespace, an element not directly inside
// <robot>, a missing or malformed attribute, a negative coefficient, a repeated element for the
// same joint, contact or probe name) throw ModelError "<source>:<line>: error: <dyson:element>:
// what". Names are not checked against the robot here.
UrdfExtension parse_urdf_extension(std::string_view urdf_text, std::string_view source_name);

}  // namespace dyson::dynamics
