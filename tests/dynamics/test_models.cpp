#include "tests/dynamics/test_models.hpp"

#include <algorithm>
#include <sstream>

#include "dynamics/joint.hpp"

namespace dyson::dynamics::testing {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  Eigen::Vector3d v;
  do v = random_vector(3, rng);
  while (v.norm() < 0.1);
  return v.normalized();
}

SpatialInertia random_inertia(std::mt19937& rng) {
  SpatialInertia inertia;
  inertia.mass = uniform(rng, 0.5, 2.0);
  inertia.com = random_vector(3, rng, 0.3);
  const Eigen::Matrix3d A = Eigen::Matrix3d::NullaryExpr([&] { return uniform(rng, -0.3, 0.3); });
  inertia.inertia_com = A * A.transpose() + 0.05 * Eigen::Matrix3d::Identity();
  return inertia;
}

SpatialInertia random_box_inertia(std::mt19937& rng) {
  SpatialInertia inertia;
  inertia.mass = uniform(rng, 0.2, 3.0);
  inertia.com = random_vector(3, rng, 0.3);
  const double a = uniform(rng, 0.05, 0.6), b = uniform(rng, 0.05, 0.6),
               c = uniform(rng, 0.05, 0.6);
  const Eigen::Vector3d principal =
      inertia.mass / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b);
  const Eigen::Matrix3d R = axis_angle_rotation(random_unit(rng), uniform(rng, -3.0, 3.0));
  inertia.inertia_com = R * principal.asDiagonal() * R.transpose();
  return inertia;
}

int random_parent(int i, Topology topology, std::mt19937& rng) {
  if (topology == Topology::chain) return i - 1;
  return std::uniform_int_distribution<int>(-1, i - 1)(rng);
}

std::string xyz(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

}  // namespace

Eigen::VectorXd random_vector(Eigen::Index size, std::mt19937& rng, double scale) {
  return Eigen::VectorXd::NullaryExpr(size, [&] { return scale * uniform(rng, -1.0, 1.0); });
}

Model random_model(int n, Topology topology, std::mt19937& rng, JointMix mix) {
  Model model;
  model.name = "random";
  for (int i = 0; i < n; ++i) {
    BodySpec spec;
    spec.body_name = "body" + std::to_string(i);
    spec.joint_name = "joint" + std::to_string(i);
    spec.parent = mix.floating_base ? (i == 0 ? -1 : std::max(0, random_parent(i, topology, rng)))
                                    : random_parent(i, topology, rng);
    const auto pick = rng() % 3;
    spec.type = pick == 0 ? JointType::prismatic : JointType::revolute;
    if (mix.spherical && pick == 1) spec.type = JointType::spherical;
    if (mix.floating_base && i == 0) spec.type = JointType::floating;
    spec.axis = random_unit(rng) * uniform(rng, 0.5, 2.0);  // add_body normalises
    spec.X_tree = {axis_angle_rotation(random_unit(rng), uniform(rng, -3.0, 3.0)),
                   random_vector(3, rng, 0.5)};
    spec.inertia = mix.box_inertia ? random_box_inertia(rng) : random_inertia(rng);
    add_body(model, spec);
  }
  if (mix.random_gravity) model.gravity = random_vector(3, rng, 10.0);
  return model;
}

std::string random_urdf(int n, Topology topology, std::mt19937& rng, JointMix mix) {
  std::ostringstream urdf;
  urdf.precision(17);
  urdf << "<robot name='random' xmlns:dyson='urn:dyson:urdf:1'>\n";
  auto link = [&](const std::string& name) {
    const SpatialInertia in = random_inertia(rng);
    // The inertia is written in a rotated inertial frame, to exercise the loader's rotation.
    urdf << "<link name='" << name << "'><inertial><origin xyz='" << xyz(in.com) << "' rpy='"
         << xyz(random_vector(3, rng, 3.0)) << "'/><mass value='" << in.mass << "'/>"
         << "<inertia ixx='" << in.inertia_com(0, 0) << "' ixy='" << in.inertia_com(0, 1)
         << "' ixz='" << in.inertia_com(0, 2) << "' iyy='" << in.inertia_com(1, 1) << "' iyz='"
         << in.inertia_com(1, 2) << "' izz='" << in.inertia_com(2, 2) << "'/></inertial></link>\n";
  };
  auto joint = [&](const std::string& name, const char* type, const std::string& parent,
                   const std::string& child) {
    urdf << "<joint name='" << name << "' type='" << type << "'><parent link='" << parent
         << "'/><child link='" << child << "'/><origin xyz='" << xyz(random_vector(3, rng, 0.5))
         << "' rpy='" << xyz(random_vector(3, rng, 3.0)) << "'/><axis xyz='"
         << xyz(random_unit(rng)) << "'/></joint>\n";
  };
  // A floating base is a root link with inertia; a fixed one is a massless world anchor.
  if (mix.floating_base) {
    urdf << "<dyson:base type='floating'/>\n";
    link("base");
  } else {
    urdf << "<link name='base'/>\n";
  }
  for (int i = 0; i < n; ++i) {
    const int parent = random_parent(i, topology, rng);
    const std::string parent_link = parent < 0 ? "base" : "link" + std::to_string(parent);
    const std::string name = "link" + std::to_string(i);
    const char* type = (rng() % 3 == 0) ? "prismatic" : (rng() % 2 ? "revolute" : "continuous");
    if (mix.spherical && rng() % 3 == 0) {
      type = "fixed";
      urdf << "<dyson:joint name='joint" << i << "' type='spherical'/>\n";
    }
    link(name);
    joint("joint" + std::to_string(i), type, parent_link, name);
    // Every third link carries a welded extra link; it becomes inertia, not a degree of freedom.
    if (i % 3 == 1) {
      link(name + "_welded");
      joint("weld" + std::to_string(i), "fixed", name, name + "_welded");
    }
  }
  urdf << "</robot>\n";
  // Revolute joints need <limit>; urdfdom requires it for revolute and prismatic types.
  std::string text = urdf.str();
  for (const char* type : {"'revolute'>", "'prismatic'>"}) {
    for (std::size_t at = text.find(type); at != std::string::npos; at = text.find(type, at + 1)) {
      text.insert(at + std::string(type).size(),
                  "<limit lower='-3' upper='3' effort='100' velocity='10'/>");
    }
  }
  return text;
}

Eigen::VectorXd random_configuration(const Model& model, std::mt19937& rng, double scale) {
  Eigen::VectorXd q = random_vector(model.nq, rng, scale);
  std::normal_distribution<double> normal;
  for (const Body& body : model.bodies) {
    const Joint& joint = body.joint;
    if (!has_quaternion(joint.type)) continue;
    // A normalised 4D Gaussian is uniform on the unit sphere, i.e. a uniform random rotation.
    auto quaternion = q.segment<4>(joint.q_index + (joint.type == JointType::floating ? 3 : 0));
    for (int k = 0; k < 4; ++k) quaternion[k] = normal(rng);
    quaternion.normalize();
  }
  return q;
}

::testing::AssertionResult vectors_near(const Eigen::VectorXd& actual,
                                        const Eigen::VectorXd& expected, double tolerance) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure()
           << "sizes differ: " << actual.size() << " vs " << expected.size();
  const double scale = std::max(1.0, expected.lpNorm<Eigen::Infinity>());
  const double error = (actual - expected).lpNorm<Eigen::Infinity>();
  if (error <= tolerance * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "max error " << error << " > " << tolerance << " * " << scale
         << "\n actual:   " << actual.transpose() << "\n expected: " << expected.transpose();
}

}  // namespace dyson::dynamics::testing
