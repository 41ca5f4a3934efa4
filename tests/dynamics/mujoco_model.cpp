#include "tests/dynamics/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace dyson::dynamics::testing {
namespace {

std::string numbers(const double* values, int count) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < count; ++i) s << (i ? " " : "") << values[i];
  return s.str();
}

std::string vec3(const Eigen::Vector3d& v) {
  return numbers(v.data(), 3);
}

// <joint> for a dyson joint, in the body frame at its origin.
std::string joint_element(const std::string& name, const Joint& joint) {
  switch (joint.type) {
    case JointType::revolute:
    case JointType::prismatic:
      return "<joint name=\"" + name + "\" type=\"" +
             (joint.type == JointType::revolute ? "hinge" : "slide") + "\" pos=\"0 0 0\" axis=\"" +
             vec3(joint.axis) + "\"/>";
    case JointType::spherical: return "<joint name=\"" + name + "\" type=\"ball\" pos=\"0 0 0\"/>";
    // MuJoCo places a free body by qpos alone, ignoring its pos/quat: set_state composes X_tree.
    case JointType::floating: return "<freejoint name=\"" + name + "\"/>";
  }
  throw std::invalid_argument("to_mjcf: joint '" + name + "': unsupported joint type");
}

void write_body(const Model& model, const std::vector<std::vector<int>>& children, int i,
                std::ostringstream& out) {
  const Body& body = model.bodies[i];
  // X_tree = jointframe_X_parent: E maps parent coordinates into joint-frame coordinates, so the
  // body's orientation in its parent (MuJoCo's quat, x_parent = R x_body) is E^T.
  // (a copy transposed in place: GCC 12 with -fsanitize warns wrongly on Matrix3d(E.transpose()))
  Eigen::Matrix3d R_parent_body = body.X_tree.E;
  R_parent_body.transposeInPlace();
  const Eigen::Quaterniond quat(R_parent_body);
  const double wxyz[4] = {quat.w(), quat.x(), quat.y(), quat.z()};
  // The principal axes are computed here, not by MuJoCo from fullinertia: its eig3 iteration
  // leaves errors of 1e-8 in the inertia, enough to miss the 1e-8 agreement in qacc.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(body.inertia.inertia_com);
  Eigen::Matrix3d axes = principal.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a proper rotation for the quat
  const Eigen::Quaterniond iquat(axes);
  const double iwxyz[4] = {iquat.w(), iquat.x(), iquat.y(), iquat.z()};
  out << "<body name=\"" << body.name << "\" pos=\"" << vec3(body.X_tree.r) << "\" quat=\""
      << numbers(wxyz, 4) << "\">\n<inertial pos=\"" << vec3(body.inertia.com) << "\" mass=\""
      << numbers(&body.inertia.mass, 1) << "\" quat=\"" << numbers(iwxyz, 4) << "\" diaginertia=\""
      << vec3(principal.eigenvalues()) << "\"/>\n"
      << joint_element(model.joint_names[i], body.joint) << "\n";
  for (int child : children[i]) write_body(model, children, child, out);
  out << "</body>\n";
}

}  // namespace

std::string to_mjcf(const Model& model) {
  std::vector<std::vector<int>> children(model.bodies.size());
  std::vector<int> roots;
  for (int i = 0; i < model.num_bodies(); ++i) {
    const int parent = model.bodies[i].parent;
    (parent < 0 ? roots : children[parent]).push_back(i);
  }
  std::ostringstream out;
  out << "<mujoco model=\"" << model.name << "\">\n"
      << "<compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n"
      << "<option gravity=\"" << vec3(model.gravity) << "\">\n"
      << "<flag contact=\"disable\" constraint=\"disable\"/>\n</option>\n"
      << "<default><joint damping=\"0\" armature=\"0\" frictionloss=\"0\" stiffness=\"0\"/>"
      << "</default>\n<worldbody>\n";
  for (int root : roots) write_body(model, children, root, out);
  out << "</worldbody>\n</mujoco>\n";
  return out.str();
}

MujocoModel::MujocoModel(const Model& model)
    : dyson_(model),
      mjcf_(to_mjcf(model)),
      T_(Eigen::MatrixXd::Identity(model.nv, model.nv)),
      Tdot_v_(Eigen::VectorXd::Zero(model.nv)) {
  // mjVFS holds 2000 file names of 1000 bytes: too big for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(mjcf_.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the virtual file");
  const int index = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[index], mjcf_.data(), mjcf_.size());
  char error[1000] = "";
  m_ = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m_) throw std::runtime_error(std::string("MuJoCo cannot load the model: ") + error);
  d_ = mj_makeData(m_);

  for (int i = 0; i < model.num_bodies(); ++i) {
    const int body = mj_name2id(m_, mjOBJ_BODY, model.bodies[i].name.c_str());
    const int joint = m_->body_jntadr[body];
    qpos_address_.push_back(m_->jnt_qposadr[joint]);
    dof_address_.push_back(m_->jnt_dofadr[joint]);
  }
}

MujocoModel::~MujocoModel() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoModel::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& tau) {
  // qvel = T v with T orthogonal (a permutation with rotation blocks), so by equal power the
  // applied force is qfrc = T^{-T} tau = T tau.
  T_.setZero(dyson_.nv, dyson_.nv);
  Tdot_v_.setZero(dyson_.nv);
  for (int i = 0; i < dyson_.num_bodies(); ++i) {
    const Body& body = dyson_.bodies[i];
    const Joint& joint = body.joint;
    const int qa = qpos_address_[i], da = dof_address_[i];
    switch (joint.type) {
      case JointType::revolute:
      case JointType::prismatic:
      case JointType::spherical:
        // Same coordinates: the angle or displacement; for a ball, the quaternion (w first) of
        // parent_R_child and the angular velocity in child coordinates.
        for (int k = 0; k < joint.nq; ++k) d_->qpos[qa + k] = q[joint.q_index + k];
        for (int k = 0; k < joint.nv; ++k) T_(da + k, joint.v_index + k) = 1.0;
        break;
      case JointType::floating: {
        // dyson: (p, Q) of the child in the joint frame, v = [omega; v_origin] in child
        // coordinates. MuJoCo: (position, quaternion) in the world, qvel = [world velocity of the
        // origin; omega in body coordinates]. The joint frame sits at X_tree in the world.
        const Eigen::Vector3d p = q.segment<3>(joint.q_index);
        const Eigen::Vector4d wxyz = q.segment<4>(joint.q_index + 3);
        const Eigen::Quaterniond Q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
        const Eigen::Matrix3d world_R_joint = body.X_tree.E.transpose();
        const Eigen::Vector3d position = body.X_tree.r + world_R_joint * p;
        const Eigen::Quaterniond world_Q_child = Eigen::Quaterniond(world_R_joint) * Q.normalized();
        const Eigen::Matrix3d R = world_Q_child.toRotationMatrix();
        for (int k = 0; k < 3; ++k) d_->qpos[qa + k] = position[k];
        d_->qpos[qa + 3] = world_Q_child.w();
        d_->qpos[qa + 4] = world_Q_child.x();
        d_->qpos[qa + 5] = world_Q_child.y();
        d_->qpos[qa + 6] = world_Q_child.z();
        T_.block<3, 3>(da, joint.v_index + 3) = R;
        T_.block<3, 3>(da + 3, joint.v_index) = Eigen::Matrix3d::Identity();
        // d/dt (R v_origin) = R (dv_origin/dt + omega x v_origin).
        const Eigen::Vector3d omega = v.segment<3>(joint.v_index);
        Tdot_v_.segment<3>(da) = R * omega.cross(v.segment<3>(joint.v_index + 3));
        break;
      }
    }
  }
  Eigen::Map<Eigen::VectorXd>(d_->qvel, m_->nv) = T_ * v;
  Eigen::Map<Eigen::VectorXd>(d_->qfrc_applied, m_->nv) = T_ * tau;
}

Eigen::VectorXd MujocoModel::qdd() const {
  // qacc = d/dt (T v) = T qdd + Tdot v.
  return T_.transpose() * (Eigen::Map<const Eigen::VectorXd>(d_->qacc, m_->nv) - Tdot_v_);
}

Eigen::MatrixXd MujocoModel::mass_matrix() const {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(m_->nv, m_->nv);
  mj_fullM(m_, full.data(), d_->qM);
  // Kinetic energy v^T M v / 2 in either coordinates: M_dyson = T^T M_mujoco T.
  return T_.transpose() * full * T_;
}

}  // namespace dyson::dynamics::testing
