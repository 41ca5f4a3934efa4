#include "dynamics/urdf_loader.hpp"

#include <string>

#include <gtest/gtest.h>

#include "dynamics/crba.hpp"
#include "dynamics/data.hpp"
#include "dynamics/rnea.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::vectors_near;

std::string link(const std::string& name, double mass, const std::string& com) {
  return "<link name='" + name + "'><inertial><origin xyz='" + com + "'/><mass value='" +
         std::to_string(mass) +
         "'/><inertia ixx='0.02' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.04'/></inertial></link>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  const bool limited = type == "revolute" || type == "prismatic";
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
         "'/><child link='" + child + "'/>" + extra +
         (limited ? "<limit lower='-1' upper='1' effort='1' velocity='1'/>" : "") + "</joint>";
}

std::string robot(const std::string& body) {
  return "<robot name='r'>" + body + "</robot>";
}

// The example pendulum loads as one continuous joint named "hinge" with its URDF dynamics values.
TEST(UrdfLoader, LoadsPendulumFile) {
  const Model model = load_urdf_file(DYSON_EXAMPLES_DIR "/pendulum/pendulum.urdf");
  EXPECT_EQ(model.name, "pendulum");
  EXPECT_EQ(model.nq, 1);
  EXPECT_EQ(model.nv, 1);
  EXPECT_EQ(model.find_joint("hinge"), 0);
  EXPECT_EQ(model.find_joint("nope"), -1);
  EXPECT_EQ(model.body_names.at(0), "rod");
  EXPECT_DOUBLE_EQ(model.bodies[0].inertia.mass, 1.0);
}

// Joints come out depth-first with each link's child joints sorted by name, fixed subtrees in
// place.
TEST(UrdfLoader, JointOrderIsDepthFirstByName) {
  // Declared in scrambled order on purpose.
  const Model model =
      load_urdf(robot("<link name='base'/>" + link("L1", 1, "0 0 0") + link("L2", 1, "0 0 0") +
                      link("L3", 1, "0 0 0") + link("L4", 1, "0 0 0") + link("L5", 1, "0 0 0") +
                      joint("z_tip", "revolute", "L2", "L3", "<axis xyz='1 0 0'/>") +
                      joint("b_arm", "continuous", "base", "L1", "<axis xyz='0 1 0'/>") +
                      joint("c_hand", "prismatic", "L4", "L5", "<axis xyz='0 0 1'/>") +
                      joint("m_weld", "fixed", "L2", "L4") +
                      joint("a_arm", "continuous", "base", "L2", "<axis xyz='0 0 1'/>")),
                "order.urdf");
  ASSERT_EQ(model.nv, 4);
  EXPECT_EQ(model.joint_names, (std::vector<std::string>{"a_arm", "c_hand", "z_tip", "b_arm"}));
  EXPECT_EQ(model.bodies[0].parent, -1);
  EXPECT_EQ(model.bodies[1].parent, 0);  // c_hand hangs off L2's body through the weld
  EXPECT_EQ(model.bodies[2].parent, 0);
  EXPECT_EQ(model.bodies[3].parent, -1);
  EXPECT_EQ(model.joint_v_index, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(model.joint_q_index, (std::vector<int>{0, 1, 2, 3}));
}

// Merging a fixed child keeps the total mass and the COM, and the dynamics equal those of the
// unmerged robot with the weld replaced by a joint held at zero.
TEST(UrdfLoader, FixedJointMergePreservesMassComAndDynamics) {
  const std::string weld_origin = "<origin xyz='0.2 0 -0.5' rpy='0.3 -0.2 0.1'/>";
  auto make = [&](const std::string& weld_type) {
    return robot("<link name='base'/>" + link("upper", 2.0, "0 0.1 -0.25") +
                 link("hand", 1.0, "0.1 0 0") +
                 joint("shoulder", "continuous", "base", "upper", "<axis xyz='0 1 0'/>") +
                 joint("weld", weld_type, "upper", "hand", weld_origin + "<axis xyz='1 0 0'/>"));
  };
  const Model merged = load_urdf(make("fixed"), "merged.urdf");
  const Model unmerged = load_urdf(make("continuous"), "unmerged.urdf");
  ASSERT_EQ(merged.nv, 1);
  ASSERT_EQ(unmerged.nv, 2);

  const SpatialInertia& body = merged.bodies[0].inertia;
  EXPECT_DOUBLE_EQ(body.mass, 3.0);
  // The hand's COM in the upper link's frame: origin + R(rpy) * (0.1, 0, 0).
  Data unmerged_data(unmerged);
  Eigen::VectorXd zero2 = Eigen::VectorXd::Zero(2);
  const Eigen::Vector3d hand_com =
      unmerged.bodies[1].X_tree.E.transpose() * Eigen::Vector3d(0.1, 0, 0) +
      unmerged.bodies[1].X_tree.r;
  EXPECT_TRUE(
      vectors_near(body.com, (2.0 * Eigen::Vector3d(0, 0.1, -0.25) + hand_com) / 3.0, 1e-15));

  Data merged_data(merged);
  for (double q : {0.0, 0.8, -2.0}) {
    const Eigen::VectorXd q1 = Eigen::VectorXd::Constant(1, q);
    const Eigen::VectorXd q2 = (Eigen::VectorXd(2) << q, 0.0).finished();
    crba(merged, merged_data, q1);
    crba(unmerged, unmerged_data, q2);
    EXPECT_NEAR(merged_data.M(0, 0), unmerged_data.M(0, 0), 1e-13);
    rnea(merged, merged_data, q1, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    rnea(unmerged, unmerged_data, q2, zero2, zero2);
    EXPECT_NEAR(merged_data.tau[0], unmerged_data.tau[0], 1e-13);  // gravity torque
  }
}

// <dynamics damping friction> lands in joint_damping / joint_friction at the joint's v index.
TEST(UrdfLoader, ReadsDampingAndFriction) {
  const Model model =
      load_urdf(robot("<link name='base'/>" + link("a", 1, "0 0 0") + link("b", 1, "0 0 0") +
                      joint("j1", "continuous", "base", "a",
                            "<axis xyz='0 0 1'/><dynamics damping='0.5' friction='0.1'/>") +
                      joint("j2", "continuous", "a", "b", "<axis xyz='0 0 1'/>")),
                "damped.urdf");
  EXPECT_TRUE(vectors_near(model.joint_damping, Eigen::Vector2d(0.5, 0.0), 0.0));
  EXPECT_TRUE(vectors_near(model.joint_friction, Eigen::Vector2d(0.1, 0.0), 0.0));
}

// Each bad description throws ModelError whose message starts with the source and names the
// culprit.
TEST(UrdfLoader, ErrorsNameSourceAndCulprit) {
  const std::string base = "<link name='base'/>" + link("arm", 1, "0 0 0");
  const struct {
    std::string text, expected;
  } cases[] = {
      {"<robot name='r'><link name='base'>", "cannot parse URDF"},
      {robot(base + joint("j", "floating", "base", "arm")), "joint 'j': floating"},
      {robot(base + joint("j", "planar", "base", "arm", "<axis xyz='0 0 1'/>")),
       "joint 'j': planar"},
      {robot(base + joint("j", "continuous", "base", "arm", "<axis xyz='0 0 0'/>")),
       "joint 'j': axis is zero"},
      {robot("<link name='base'/>" + link("arm", -1, "0 0 0") +
             joint("j", "continuous", "base", "arm", "<axis xyz='0 0 1'/>")),
       "link 'arm': negative mass"},
      {robot("<link name='base'/><link name='arm'><inertial><mass value='1'/><inertia ixx='1' "
             "ixy='0' ixz='0' iyy='-1' iyz='0' izz='1'/></inertial></link>" +
             joint("j", "continuous", "base", "arm", "<axis xyz='0 0 1'/>")),
       "link 'arm': rotational inertia is not positive definite"},
      {robot("<link name='base'/><link name='arm'/>" +
             joint("j", "prismatic", "base", "arm", "<axis xyz='0 0 1'/>")),
       "joint 'j': the links it moves have no inertia"},
  };
  for (const auto& c : cases) {
    try {
      load_urdf(c.text, "bad.urdf");
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const ModelError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("bad.urdf: error: ", 0), 0u) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
  }
}

// A missing file is a ModelError naming the path.
TEST(UrdfLoader, MissingFile) {
  EXPECT_THROW(load_urdf_file("/nonexistent/robot.urdf"), ModelError);
}

}  // namespace
}  // namespace dyson::dynamics
