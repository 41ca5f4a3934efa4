#include "dynamics/urdf_loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <tinyxml2.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/data.hpp"
#include "dynamics/urdf_extension.hpp"

namespace dyson::dynamics {
namespace {

class UrdfConverter {
 public:
  explicit UrdfConverter(std::string_view source) : source_(source) {}

  Model convert(std::string_view text) {
    // Strict XML first (tinyxml2: a located error), and no joint loops, before urdfdom reads the
    // text with its more lenient TinyXML: what it accepts and then refuses can leak.
    extension_ = parse_urdf_extension(text, source_);
    check_joints_form_no_loop(text);
    urdf::ModelInterfaceSharedPtr urdf_model;
    try {
      urdf_model = urdf::parseURDF(std::string(text));
    } catch (const std::exception& e) {
      fail(std::string("cannot parse URDF: ") + e.what());
    }
    if (!urdf_model || !urdf_model->getRoot())
      fail("cannot parse URDF (malformed XML or not a valid robot tree; urdfdom logged why)");

    check_extension_names(*urdf_model);

    urdf_model_ = urdf_model;
    model_.name = urdf_model->getName();
    model_.base = extension_.base;
    const urdf::Link& root = *urdf_model->getRoot();
    if (model_.base == BaseType::floating) {
      // The root link becomes body 0 on a floating joint named after it (there is no URDF joint).
      if (urdf_model->getJoint(root.name))
        fail_extension(extension_.base_line, "dyson:base",
                       "the floating base's joint takes the root link's name '" + root.name +
                           "', but a URDF joint already has that name");
      BodySpec spec;
      spec.body_name = root.name;
      spec.joint_name = root.name;
      spec.type = JointType::floating;
      spec.inertia = link_inertia(root, true);
      const int body = add_body(model_, spec);
      visit(root, body, SpatialTransform::identity());
    } else {
      link_inertia(root, false);  // welded to the world: only the mass sign matters
      visit(root, -1, SpatialTransform::identity());
    }
    for (Body& body : model_.bodies) body.I = body.inertia.matrix();
    add_contact_points();
    check_articulated_inertia();
    return std::move(model_);
  }

  // Default stiffness and damping of a limit spring (docs/dynamics.md): stiff enough that 100 N m
  // bends a limit by 0.1 rad, damped near critically for a 0.1 kg m^2 link, and stable with
  // explicit integrators at 1 ms for links down to about 0.01 kg m^2.
  static constexpr double kDefaultLimitStiffness = 1000.0;
  static constexpr double kDefaultLimitDamping = 10.0;

 private:
  // urdfdom links parent to child with shared pointers as it reads the joints: a joint that
  // makes a link its own ancestor (its own parent, or a loop through several joints) leaks the
  // model that urdfdom then refuses (found by fuzzing). Such a joint is refused first, by name.
  // Iterative depth-first search over the joints' parent -> child edges.
  void check_joints_form_no_loop(std::string_view text) const {
    tinyxml2::XMLDocument document;
    if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
      return;  // refused before
    const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
    if (robot == nullptr) return;
    struct Edge {
      std::string child, joint;
    };
    std::map<std::string, std::vector<Edge>> children;
    for (const auto* joint = robot->FirstChildElement("joint"); joint != nullptr;
         joint = joint->NextSiblingElement("joint")) {
      const auto* parent = joint->FirstChildElement("parent");
      const auto* child = joint->FirstChildElement("child");
      const char* parent_link = parent ? parent->Attribute("link") : nullptr;
      const char* child_link = child ? child->Attribute("link") : nullptr;
      if (parent_link == nullptr || child_link == nullptr) continue;  // urdfdom says why
      const char* name = joint->Attribute("name");
      children[parent_link].push_back({child_link, name ? name : ""});
    }
    enum class Mark { on_path, done };
    std::map<std::string, Mark> marks;
    for (const auto& [start, unused] : children) {
      if (marks.count(start)) continue;
      struct Visit {
        const std::string* link;
        std::size_t next = 0;
      };
      std::vector<Visit> path{{&start}};
      marks[start] = Mark::on_path;
      while (!path.empty()) {
        Visit& top = path.back();
        const auto edges = children.find(*top.link);
        if (edges == children.end() || top.next == edges->second.size()) {
          marks[*top.link] = Mark::done;
          path.pop_back();
          continue;
        }
        const Edge& edge = edges->second[top.next++];
        const auto mark = marks.find(edge.child);
        if (mark == marks.end()) {
          marks[edge.child] = Mark::on_path;
          path.push_back({&edge.child});
        } else if (mark->second == Mark::on_path) {
          fail_at("joint", edge.joint,
                  "makes link '" + edge.child +
                      "' its own ancestor: the joints of a URDF must form a tree, not a loop");
        }
      }
    }
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw ModelError(source_ + ": error: " + message);
  }
  [[noreturn]] void fail_at(const char* kind, const std::string& name,
                            const std::string& message) const {
    fail(std::string(kind) + " '" + name + "': " + message);
  }
  [[noreturn]] void fail_extension(int line, const char* element,
                                   const std::string& message) const {
    throw ModelError(source_ + ":" + std::to_string(line) + ": error: <" + element +
                     ">: " + message);
  }

  // Every name in the extension must exist, and every override must fit the joint's URDF type.
  void check_extension_names(const urdf::ModelInterface& urdf_model) {
    auto find_joint = [&](const std::string& name, int line, const char* element) {
      const urdf::JointConstSharedPtr joint = urdf_model.getJoint(name);
      if (!joint) fail_extension(line, element, "no joint named '" + name + "'");
      return joint;
    };
    for (const auto& ball : extension_.ball_joints) {
      const auto joint = find_joint(ball.joint, ball.line, "dyson:joint");
      if (joint->type != urdf::Joint::FIXED)
        fail_extension(ball.line, "dyson:joint",
                       "joint '" + ball.joint +
                           "' must be declared type=\"fixed\" in the URDF to become spherical");
      ball_joints_.insert(ball.joint);
    }
    for (const auto& limit : extension_.limits) {
      const auto joint = find_joint(limit.joint, limit.line, "dyson:limit");
      const bool one_dof = joint->type == urdf::Joint::REVOLUTE ||
                           joint->type == urdf::Joint::CONTINUOUS ||
                           joint->type == urdf::Joint::PRISMATIC;
      if (!one_dof || ball_joints_.count(limit.joint))
        fail_extension(limit.line, "dyson:limit",
                       "joint '" + limit.joint +
                           "': limits apply to revolute, continuous and prismatic joints only");
      if (!limit.lower && !limit.upper && !urdf_bounds(*joint))
        fail_extension(limit.line, "dyson:limit",
                       "joint '" + limit.joint +
                           "' has no bounds: give lower and/or upper (the URDF <limit> has none)");
      limits_[limit.joint] = &limit;
    }
    for (const auto& friction : extension_.frictions) {
      const auto joint = find_joint(friction.joint, friction.line, "dyson:friction");
      if (joint->type == urdf::Joint::FIXED && !ball_joints_.count(friction.joint))
        fail_extension(friction.line, "dyson:friction",
                       "joint '" + friction.joint + "' is fixed (welded); it cannot have friction");
      frictions_[friction.joint] = &friction;
    }
    for (const auto& contact : extension_.contacts)
      if (!urdf_model.getLink(contact.link))
        fail_extension(contact.line, "dyson:contact",
                       "contact '" + contact.name + "': no link named '" + contact.link + "'");
    for (const auto& probe : extension_.probes)
      if (!urdf_model.getLink(probe.link))
        fail_extension(probe.line, "dyson:probe",
                       "probe '" + probe.name + "': no link named '" + probe.link + "'");
  }

  // The URDF <limit lower upper> of a revolute or prismatic joint, when it bounds anything
  // (urdfdom reads absent bounds as 0, so lower >= upper means "no bounds").
  static std::optional<std::pair<double, double>> urdf_bounds(const urdf::Joint& joint) {
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::PRISMATIC)
      return std::nullopt;
    if (!joint.limits || !(joint.limits->lower < joint.limits->upper)) return std::nullopt;
    return std::make_pair(joint.limits->lower, joint.limits->upper);
  }

  // The limit spring of a 1-DOF joint: the extension's values where given, else the URDF bounds
  // with the default stiffness and damping.
  JointLimit joint_limit(const urdf::Joint& joint) const {
    JointLimit limit;
    const auto bounds = urdf_bounds(joint);
    const auto found = limits_.find(joint.name);
    if (!bounds && found == limits_.end()) return limit;
    if (bounds) std::tie(limit.lower, limit.upper) = *bounds;
    limit.stiffness = kDefaultLimitStiffness;
    limit.damping = kDefaultLimitDamping;
    if (found != limits_.end()) {
      const UrdfExtension::Limit& given = *found->second;
      limit.lower = given.lower.value_or(limit.lower);
      limit.upper = given.upper.value_or(limit.upper);
      limit.stiffness = given.stiffness.value_or(limit.stiffness);
      limit.damping = given.damping.value_or(limit.damping);
      if (!(limit.lower <= limit.upper))
        fail_extension(given.line, "dyson:limit",
                       "joint '" + joint.name + "': lower " + std::to_string(limit.lower) +
                           " > upper " + std::to_string(limit.upper) +
                           " (one bound is taken from the URDF <limit>)");
    }
    return limit;
  }

  // Friction: URDF <dynamics damping friction>, overridden by <dyson:friction viscous coulomb>.
  JointFriction joint_friction(const urdf::Joint& joint) const {
    JointFriction friction;
    if (joint.dynamics) {
      friction.viscous = joint.dynamics->damping;
      friction.coulomb = joint.dynamics->friction;
      if (!(friction.viscous >= 0.0)) fail_at("joint", joint.name, "damping must be >= 0");
      if (!(friction.coulomb >= 0.0)) fail_at("joint", joint.name, "friction must be >= 0");
    }
    const auto found = frictions_.find(joint.name);
    if (found != frictions_.end()) {
      friction.viscous = found->second->viscous.value_or(friction.viscous);
      friction.coulomb = found->second->coulomb.value_or(friction.coulomb);
    }
    return friction;
  }

  // Contact points, moved from link into body coordinates (a link merged by fixed joints lies in
  // its body's frame at link_frames_).
  void add_contact_points() {
    for (const auto& contact : extension_.contacts) {
      model_.contact_points.push_back(
          body_point(contact, "contact", "so it cannot touch the terrain"));
    }
    for (const auto& probe : extension_.probes) {
      model_.probes.push_back(body_point(probe, "probe", "so it does not move over the terrain"));
    }
  }

  // A contact point or probe (`what`) in its body's coordinates; `why` a welded link is refused.
  ContactPoint body_point(const UrdfExtension::Contact& spec, const std::string& what,
                          const std::string& why) const {
    const auto& [body, X_link_body] = link_frames_.at(spec.link);
    if (body < 0)
      fail_extension(
          spec.line, ("dyson:" + what).c_str(),
          what + " '" + spec.name + "': link '" + spec.link + "' is welded to the world, " + why);
    return {spec.name, body, X_link_body.E.transpose() * spec.xyz + X_link_body.r};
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
    link_frames_.insert_or_assign(link.name, std::make_pair(body, X_link_body));
    add_visuals(link, body, X_link_body);
    std::vector<urdf::JointSharedPtr> joints = link.child_joints;
    std::sort(joints.begin(), joints.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointSharedPtr& joint : joints) {
      const urdf::LinkSharedPtr child = find_child(link, *joint);
      const SpatialTransform X_joint_body =
          to_transform(joint->parent_to_joint_origin_transform) * X_link_body;
      switch (joint->type) {
        case urdf::Joint::FIXED: {
          if (ball_joints_.count(joint->name)) {
            visit(*child, add_moving_body(*joint, *child, body, X_joint_body),
                  SpatialTransform::identity());
            break;
          }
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
          fail_at("joint", joint->name,
                  "floating joints are not supported inside the tree; for a free root link "
                  "use <dyson:base type=\"floating\"/>");
        case urdf::Joint::PLANAR: fail_at("joint", joint->name, "planar joints are not supported");
        default: fail_at("joint", joint->name, "unknown joint type");
      }
    }
  }

  // The link's <visual> shapes, placed in its body's frame (visual.hpp). Sizes must be finite and
  // positive; a mesh's file name is kept as data (the recording resolves it, never the compiler).
  void add_visuals(const urdf::Link& link, int body, const SpatialTransform& X_link_body) {
    for (const urdf::VisualSharedPtr& visual : link.visual_array) {
      if (!visual || !visual->geometry) continue;
      Visual shape;
      shape.body = body;
      shape.link = link.name;
      const SpatialTransform X_visual_body = to_transform(visual->origin) * X_link_body;
      shape.position = X_visual_body.r;
      shape.rotation =
          Eigen::Quaterniond(Eigen::Matrix3d(X_visual_body.E.transpose())).normalized();
      if (!shape.position.allFinite() || !shape.rotation.coeffs().allFinite())
        fail_at("link", link.name, "a <visual> origin is not finite");
      shape.geometry = visual_geometry(link, *visual->geometry);
      const urdf::MaterialSharedPtr material =
          visual->material ? visual->material : urdf_model_->getMaterial(visual->material_name);
      if (material &&
          material->color.r + material->color.g + material->color.b + material->color.a > 0.0f) {
        shape.color = {material->color.r, material->color.g, material->color.b, material->color.a};
        shape.color = shape.color.cwiseMax(0.0).cwiseMin(1.0);
        shape.has_color = shape.color.allFinite();
        if (!shape.has_color) shape.color = Visual().color;
      }
      model_.visuals.push_back(std::move(shape));
    }
  }

  VisualGeometry visual_geometry(const urdf::Link& link, const urdf::Geometry& geometry) const {
    VisualGeometry shape;
    const auto positive = [&](double value, const char* what) {
      if (!(value > 0.0) || !std::isfinite(value))
        fail_at("link", link.name,
                std::string("<visual> ") + what + " must be a positive number, got " +
                    std::to_string(value));
      return value;
    };
    switch (geometry.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(geometry);
        shape.type = VisualGeometry::Type::box;
        shape.size = {positive(box.dim.x, "box size x"), positive(box.dim.y, "box size y"),
                      positive(box.dim.z, "box size z")};
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        shape.type = VisualGeometry::Type::cylinder;
        shape.radius = positive(cylinder.radius, "cylinder radius");
        shape.length = positive(cylinder.length, "cylinder length");
        break;
      }
      case urdf::Geometry::SPHERE:
        shape.type = VisualGeometry::Type::sphere;
        shape.radius = positive(static_cast<const urdf::Sphere&>(geometry).radius, "sphere radius");
        break;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
        shape.type = VisualGeometry::Type::mesh;
        shape.mesh_filename = mesh.filename;
        shape.scale = {mesh.scale.x, mesh.scale.y, mesh.scale.z};
        if (!shape.scale.allFinite() || shape.scale.cwiseAbs().minCoeff() == 0.0)
          fail_at("link", link.name, "<visual> mesh scale must be finite and non-zero");
        break;
      }
    }
    return shape;
  }

  urdf::LinkSharedPtr find_child(const urdf::Link& link, const urdf::Joint& joint) const {
    for (const urdf::LinkSharedPtr& child : link.child_links)
      if (child->name == joint.child_link_name) return child;
    fail_at("joint", joint.name, "child link '" + joint.child_link_name + "' not found");
  }

  int add_moving_body(const urdf::Joint& joint, const urdf::Link& child, int parent,
                      const SpatialTransform& X_tree) {
    BodySpec spec;
    spec.body_name = child.name;
    spec.joint_name = joint.name;
    spec.parent = parent;
    spec.X_tree = X_tree;
    spec.inertia = link_inertia(child, true);
    spec.friction = joint_friction(joint);
    if (joint.type == urdf::Joint::FIXED) {  // made spherical by <dyson:joint>
      spec.type = JointType::spherical;
    } else {
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (!axis.allFinite() || !(axis.norm() > 1e-12))
        fail_at("joint", joint.name, "axis is zero or not finite");
      spec.type = joint.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
      spec.axis = axis;
      spec.limit = joint_limit(joint);
    }
    return add_body(model_, spec);
  }

  // ABA divides by D_i = S_i^T IA_i S_i. If what a joint moves has no inertia along its motion
  // (a massless subtree, or a point mass on a revolute axis), D_i = 0 and forward dynamics is
  // undefined. Checked at the neutral configuration (configuration-dependent cases are not caught).
  void check_articulated_inertia() const {
    Data data(model_);
    const Eigen::VectorXd neutral_q = neutral_configuration(model_);
    const Eigen::VectorXd zero_v = Eigen::VectorXd::Zero(model_.nv);
    aba(model_, data, neutral_q, zero_v, zero_v);
    // D_i from the articulated inertias ABA left (data.D is not formed for a floating root).
    std::vector<JointMatrix> D(data.oIA.size());
    double scale = 1.0;
    for (int i = 0; i < model_.num_bodies(); ++i) {
      D[i] = data.oS[i].transpose() * data.oIA[i] * data.oS[i];
      scale = std::max(scale, D[i].cwiseAbs().maxCoeff());
    }
    for (int i = 0; i < model_.num_bodies(); ++i) {
      const double min_eigenvalue =
          Eigen::SelfAdjointEigenSolver<JointMatrix>(D[i], Eigen::EigenvaluesOnly)
              .eigenvalues()
              .minCoeff();
      if (!(min_eigenvalue > 1e-12 * scale))
        fail_at("joint", model_.joint_names[i],
                "the links it moves have no inertia along its axis (articulated inertia " +
                    std::to_string(min_eigenvalue) + "), so its acceleration is undefined");
    }
  }

  std::string source_;
  urdf::ModelInterfaceSharedPtr urdf_model_;  // for the named materials of <visual> elements
  Model model_;
  UrdfExtension extension_;
  std::set<std::string> ball_joints_;                          // URDF fixed joints made spherical
  std::map<std::string, const UrdfExtension::Limit*> limits_;  // by joint name
  std::map<std::string, const UrdfExtension::Friction*> frictions_;  // by joint name
  // Each link's body (-1 = the world) and link_X_body, filled by visit().
  std::map<std::string, std::pair<int, SpatialTransform>> link_frames_;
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
