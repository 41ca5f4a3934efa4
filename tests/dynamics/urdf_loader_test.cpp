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

// Each bad description throws ModelError whose message starts with the source (and the line,
// for XML errors) and names the culprit.
TEST(UrdfLoader, ErrorsNameSourceAndCulprit) {
  const std::string base = "<link name='base'/>" + link("arm", 1, "0 0 0");
  const struct {
    std::string text, expected;
  } cases[] = {
      {"<robot name='r'><link name='base'>", "cannot parse XML"},
      // TinyXML, which urdfdom reads with, accepts this; the loader refuses it first.
      {robot(base + "<\bdyson:friction joint='j'/>"), "bad.urdf:1: error: cannot parse XML"},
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
      // "bad.urdf: error: ...", or "bad.urdf:LINE: error: ..." where the XML says where.
      const bool located =
          message.rfind("bad.urdf: error: ", 0) == 0 ||
          (message.rfind("bad.urdf:", 0) == 0 &&
           message.find(": error: ") == message.find_first_not_of("0123456789", 9));
      EXPECT_TRUE(located) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
  }
}

// Joints that make a link its own ancestor are refused by name before urdfdom reads them:
// urdfdom leaked such a model (its parent-to-child shared pointers formed a cycle; found by
// fuzzing, tests/fuzz/corpus/urdf/found-joint-loop-leak). Under LeakSanitizer a leak here fails.
TEST(UrdfLoader, JointLoopsAreRefusedByName) {
  const std::string links = "<link name='base'/>" + link("a", 1, "0 0 0") + link("b", 1, "0 0 0");
  const std::string axis = "<axis xyz='0 0 1'/>";
  const struct {
    std::string text, expected;
  } cases[] = {
      {robot(links + joint("ja", "continuous", "base", "a", axis) +
             joint("self", "continuous", "a", "a", axis)),
       "joint 'self': makes link 'a' its own ancestor"},
      {robot(links + joint("ja", "continuous", "base", "a", axis) +
             joint("jb", "continuous", "a", "b", axis) +
             joint("back", "continuous", "b", "a", axis)),
       "joint 'back': makes link 'a' its own ancestor"},
  };
  for (const auto& c : cases) {
    try {
      load_urdf(c.text, "loop.urdf");
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("loop.urdf: error: " + c.expected), std::string::npos)
          << e.what();
    }
  }
}

// A visual on a link welded by a fixed joint moves with the parent's body: its placement is the
// fixed joint's origin composed with the visual's, the same composition that places a contact
// point given at the same spot of the welded link (a second route to the same numbers).
TEST(UrdfLoader, VisualsOfWeldedLinksArePlacedInTheirBodysFrame) {
  const std::string hand =
      "<link name='hand'><visual><origin xyz='1 0 0' rpy='0 0 1.5707963267948966'/>"
      "<geometry><box size='0.1 0.2 0.3'/></geometry><material name='red'/></visual></link>";
  const Model model = load_urdf(
      "<robot name='r' xmlns:dyson='urn:dyson:urdf:1'><material name='red'><color rgba='1 0 0 "
      "1'/></material><link name='base'/>" +
          link("arm", 1, "0 0 0") + hand +
          joint("j", "continuous", "base", "arm", "<axis xyz='0 0 1'/>") +
          joint("weld", "fixed", "arm", "hand",
                "<origin xyz='0 0 1' rpy='0 0 1.5707963267948966'/>") +
          "<dyson:contact name='c' link='hand' xyz='1 0 0'/></robot>",
      "visual.urdf");
  ASSERT_EQ(model.visuals.size(), 1u);
  const Visual& visual = model.visuals[0];
  EXPECT_EQ(visual.body, model.find_body("arm"));
  EXPECT_EQ(visual.link, "hand");
  EXPECT_TRUE(vectors_near(visual.position, model.contact_points.at(0).point, 1e-12));
  EXPECT_TRUE(vectors_near(visual.position, Eigen::Vector3d(0, 1, 1), 1e-12));
  // Two quarter turns about z: a half turn.
  EXPECT_TRUE(visual.rotation.toRotationMatrix().isApprox(
      Eigen::AngleAxisd(3.141592653589793, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_EQ(visual.geometry.type, VisualGeometry::Type::box);
  EXPECT_TRUE(vectors_near(visual.geometry.size, Eigen::Vector3d(0.1, 0.2, 0.3), 0.0));
  EXPECT_TRUE(visual.has_color);
  EXPECT_TRUE(vectors_near(visual.color, Eigen::Vector4d(1, 0, 0, 1), 0.0));
}

// Every URDF shape type is read, a mesh's file name kept as data; the world's own links keep
// body -1.
TEST(UrdfLoader, ReadsEveryVisualShape) {
  const auto visual = [](const std::string& geometry) {
    return "<visual><geometry>" + geometry + "</geometry></visual>";
  };
  const Model model = load_urdf(
      robot("<link name='base'>" + visual("<sphere radius='0.5'/>") + "</link>" +
            "<link name='arm'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' "
            "iyy='1' iyz='0' izz='1'/></inertial>" +
            visual("<cylinder radius='0.1' length='2'/>") +
            visual("<mesh filename='meshes/a\"b;c.stl' scale='2 2 2'/>") + "</link>" +
            joint("j", "continuous", "base", "arm", "<axis xyz='0 0 1'/>")),
      "shapes.urdf");
  ASSERT_EQ(model.visuals.size(), 3u);
  EXPECT_EQ(model.visuals[0].body, -1);
  EXPECT_EQ(model.visuals[0].geometry.type, VisualGeometry::Type::sphere);
  EXPECT_DOUBLE_EQ(model.visuals[0].geometry.radius, 0.5);
  EXPECT_FALSE(model.visuals[0].has_color);
  EXPECT_EQ(model.visuals[1].geometry.type, VisualGeometry::Type::cylinder);
  EXPECT_DOUBLE_EQ(model.visuals[1].geometry.length, 2.0);
  EXPECT_EQ(model.visuals[2].geometry.type, VisualGeometry::Type::mesh);
  EXPECT_EQ(model.visuals[2].geometry.mesh_filename, "meshes/a\"b;c.stl");
  EXPECT_TRUE(vectors_near(model.visuals[2].geometry.scale, Eigen::Vector3d(2, 2, 2), 0.0));
}

// A shape of no size is an error that names the link.
TEST(UrdfLoader, RejectsVisualsOfNoSize) {
  const std::string text = robot(
      "<link name='base'/><link name='arm'><inertial><mass value='1'/><inertia ixx='1' "
      "ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial><visual><geometry><box "
      "size='1 -1 1'/></geometry></visual></link>" +
      joint("j", "continuous", "base", "arm", "<axis xyz='0 0 1'/>"));
  try {
    load_urdf(text, "bad.urdf");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'arm': <visual> box size y must be a positive"),
              std::string::npos)
        << e.what();
  }
}

// A missing file is a ModelError naming the path.
TEST(UrdfLoader, MissingFile) {
  EXPECT_THROW(load_urdf_file("/nonexistent/robot.urdf"), ModelError);
}

}  // namespace
}  // namespace dyson::dynamics
