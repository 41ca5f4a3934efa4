#include "dynamics/urdf_loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "dynamics/aba.hpp"
#include "dynamics/data.hpp"

namespace dyson::dynamics {
namespace {

class UrdfConverter {
 public:
  explicit UrdfConverter(std::string_view source) : source_(source) {}

  Model convert(std::string_view text) {
    urdf::ModelInterfaceSharedPtr urdf_model;
    try {
      urdf_model = urdf::parseURDF(std::string(text));
    } catch (const std::exception& e) {
      fail(std::string("cannot parse URDF: ") + e.what());
    }
    if (!urdf_model || !urdf_model->getRoot())
      fail("cannot parse URDF (malformed XML or not a valid robot tree; urdfdom logged why)");

    model_.name = urdf_model->getName();
    link_inertia(*urdf_model->getRoot(), false);  // welded to the world: only the mass sign matters
    visit(*urdf_model->getRoot(), -1, SpatialTransform::identity());
    for (Body& body : model_.bodies) body.I = body.inertia.matrix();
    check_articulated_inertia();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw ModelError(source_ + ": error: " + message);
  }
  [[noreturn]] void fail_at(const char* kind, const std::string& name,
                            const std::string& message) const {
    fail(std::string(kind) + " '" + name + "': " + message);
  }

  static SpatialTransform to_transform(const urdf::Pose& pose) {
    // The pose places a child frame in its parent frame: x_parent = R x_child + p, which is the
    // Plücker transform child_X_parent with E = R^T, r = p.
    const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                      pose.rotation.z);
    return {rotation.normalized().toRotationMatrix().transpose(),
            Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z)};
  }

  // The link's inertia in its own frame; `moves` enables the checks that only matter for links
  // that are not welded to the world.
  SpatialInertia link_inertia(const urdf::Link& link, bool moves) const {
    SpatialInertia result;
    if (!link.inertial) return result;
    const urdf::Inertial& in = *link.inertial;
    if (!std::isfinite(in.mass)) fail_at("link", link.name, "mass is not a finite number");
    if (in.mass < 0.0) fail_at("link", link.name, "negative mass " + std::to_string(in.mass));
    Eigen::Matrix3d I_inertial;
    I_inertial << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I_inertial.allFinite()) fail_at("link", link.name, "inertia is not finite");
    const SpatialTransform X_inertial_link = to_transform(in.origin);
    const Eigen::Matrix3d R_link_inertial = X_inertial_link.E.transpose();
    result.mass = in.mass;
    result.com = X_inertial_link.r;
    result.inertia_com = R_link_inertial * I_inertial * R_link_inertial.transpose();
    if (moves) {
      const double min_eigenvalue =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I_inertial, Eigen::EigenvaluesOnly)
              .eigenvalues()
              .minCoeff();
      // A body with mass needs a positive-definite rotational inertia; a massless link may have
      // none, but never a negative one.
      if (in.mass > 0.0 ? !(min_eigenvalue > 0.0) : min_eigenvalue < 0.0)
        fail_at("link", link.name,
                "rotational inertia is not positive definite (smallest eigenvalue " +
                    std::to_string(min_eigenvalue) + ")");
    }
    return result;
  }

  // Depth-first pre-order walk (see urdf_loader.hpp). `body` is the body this link is welded to
  // (-1 = the world) and X_link_body places the link frame in that body's frame.
  void visit(const urdf::Link& link, int body, const SpatialTransform& X_link_body) {
    std::vector<urdf::JointSharedPtr> joints = link.child_joints;
    std::sort(joints.begin(), joints.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointSharedPtr& joint : joints) {
      const urdf::LinkSharedPtr child = find_child(link, *joint);
      const SpatialTransform X_joint_body =
          to_transform(joint->parent_to_joint_origin_transform) * X_link_body;
      switch (joint->type) {
        case urdf::Joint::FIXED: {
          const SpatialInertia inertia = link_inertia(*child, body >= 0);
          if (body >= 0) {
            SpatialInertia& target = model_.bodies[body].inertia;
            target = target + inertia.expressed_in_parent(X_joint_body);
          }
          visit(*child, body, X_joint_body);
          break;
        }
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
          visit(*child, add_moving_body(*joint, *child, body, X_joint_body),
                SpatialTransform::identity());
          break;
        case urdf::Joint::FLOATING:
          fail_at("joint", joint->name, "floating joints are not supported (yet)");
        case urdf::Joint::PLANAR: fail_at("joint", joint->name, "planar joints are not supported");
        default: fail_at("joint", joint->name, "unknown joint type");
      }
    }
  }

  urdf::LinkSharedPtr find_child(const urdf::Link& link, const urdf::Joint& joint) const {
    for (const urdf::LinkSharedPtr& child : link.child_links)
      if (child->name == joint.child_link_name) return child;
    fail_at("joint", joint.name, "child link '" + joint.child_link_name + "' not found");
  }

  int add_moving_body(const urdf::Joint& joint, const urdf::Link& child, int parent,
                      const SpatialTransform& X_tree) {
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite() || !(axis.norm() > 1e-12))
      fail_at("joint", joint.name, "axis is zero or not finite");
    BodySpec spec;
    spec.body_name = child.name;
    spec.joint_name = joint.name;
    spec.parent = parent;
    spec.type = joint.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    spec.axis = axis;
    spec.X_tree = X_tree;
    spec.inertia = link_inertia(child, true);
    if (joint.dynamics) {
      spec.damping = joint.dynamics->damping;
      spec.friction = joint.dynamics->friction;
      if (!(spec.damping >= 0.0)) fail_at("joint", joint.name, "damping must be >= 0");
      if (!(spec.friction >= 0.0)) fail_at("joint", joint.name, "friction must be >= 0");
    }
    return add_body(model_, spec);
  }

  // ABA divides by D_i = S_i^T IA_i S_i. If what a joint moves has no inertia along its motion
  // (a massless subtree, or a point mass on a revolute axis), D_i = 0 and forward dynamics is
  // undefined. Checked at q = 0 (configuration-dependent cases are not caught).
  void check_articulated_inertia() const {
    Data data(model_);
    const Eigen::VectorXd zero_q = Eigen::VectorXd::Zero(model_.nq);
    const Eigen::VectorXd zero_v = Eigen::VectorXd::Zero(model_.nv);
    aba(model_, data, zero_q, zero_v, zero_v);
    double scale = 1.0;
    for (const JointMatrix& D : data.D) scale = std::max(scale, D.cwiseAbs().maxCoeff());
    for (int i = 0; i < model_.num_bodies(); ++i) {
      const double min_eigenvalue =
          Eigen::SelfAdjointEigenSolver<JointMatrix>(data.D[i], Eigen::EigenvaluesOnly)
              .eigenvalues()
              .minCoeff();
      if (!(min_eigenvalue > 1e-12 * scale))
        fail_at("joint", model_.joint_names[i],
                "the links it moves have no inertia along its axis (articulated inertia " +
                    std::to_string(min_eigenvalue) + "), so its acceleration is undefined");
    }
  }

  std::string source_;
  Model model_;
};

}  // namespace

Model load_urdf(std::string_view urdf_text, std::string_view source_name) {
  return UrdfConverter(source_name).convert(urdf_text);
}

Model load_urdf_file(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError(path.string() + ": error: cannot open file");
  std::ostringstream text;
  text << file.rdbuf();
  return load_urdf(text.str(), path.string());
}

}  // namespace dyson::dynamics
