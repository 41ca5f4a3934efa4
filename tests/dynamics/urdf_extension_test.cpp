// The Dyson URDF extension (docs/dynamics.md): every element, its defaults, and every error. The
// parser is exercised through load_urdf, which also checks the names against the robot.
#include "dynamics/urdf_extension.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "dynamics/configuration.hpp"
#include "dynamics/data.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/test_models.hpp"

namespace dyson::dynamics {
namespace {

using testing::vectors_near;

std::string link(const std::string& name, double mass = 1.0) {
  return "<link name='" + name + "'><inertial><origin xyz='0.01 0.02 0.03'/><mass value='" +
         std::to_string(mass) +
         "'/><inertia ixx='0.02' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.04'/></inertial></link>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
         "'/><child link='" + child + "'/>" + extra + "</joint>";
}

// A hopper-like robot: a torso, a ball hip (declared fixed), a knee with URDF limits and dynamics,
// a continuous ankle, and a foot plate welded to the shank.
std::string robot(const std::string& extension, const std::string& xmlns = "dyson") {
  return "<robot name='hopper' xmlns:" + xmlns + "='urn:dyson:urdf:1'>" + extension +
         link("torso", 10) + link("thigh") + link("shank") + link("foot_plate", 0.5) + link("toe") +
         joint("hip", "fixed", "torso", "thigh", "<origin xyz='0 0 -0.2'/>") +
         joint("knee", "revolute", "thigh", "shank",
               "<origin xyz='0 0 -0.4'/><axis xyz='0 1 0'/>"
               "<limit lower='-2' upper='0.1' effort='1' velocity='1'/>"
               "<dynamics damping='0.3' friction='0.2'/>") +
         joint("plate", "fixed", "shank", "foot_plate",
               "<origin xyz='0 0 -0.4' rpy='0 0 1.5707963267948966'/>") +
         joint("ankle", "continuous", "foot_plate", "toe", "<axis xyz='1 0 0'/>") + "</robot>";
}

// Everything together: floating base, ball hip, limits, friction and contacts.
constexpr const char* kFull = R"(
  <dyson:base type="floating"/>
  <dyson:joint name="hip" type="spherical"/>
  <dyson:limit joint="knee" lower="-2.5" upper="0" stiffness="500" damping="5"/>
  <dyson:friction joint="knee" viscous="0.1" coulomb="0.5"/>
  <dyson:friction joint="hip" viscous="0.05"/>
  <dyson:contact name="heel" link="foot_plate" xyz="-0.05 0 -0.03"/>
  <dyson:contact name="toe_tip" link="toe" xyz="0.1 0 0"/>
)";

// Without the extension the same robot has a fixed base and a welded hip: only knee and ankle move.
TEST(UrdfExtension, AbsentMeansFixedBaseAndWeldedJoints) {
  const Model model = load_urdf(robot(""), "hopper.urdf");
  EXPECT_EQ(model.base, BaseType::fixed);
  EXPECT_EQ(model.joint_names, (std::vector<std::string>{"knee", "ankle"}));
  EXPECT_TRUE(model.contact_points.empty());
}

// <dyson:base type="floating">: the root link is body 0 on a 7/6 floating joint named after it,
// with its own inertia; <dyson:joint type="spherical"> makes the fixed hip a 4/3 ball joint.
TEST(UrdfExtension, FloatingBaseAndBallJoint) {
  const Model model = load_urdf(robot(kFull), "hopper.urdf");
  EXPECT_EQ(model.base, BaseType::floating);
  ASSERT_EQ(model.joint_names, (std::vector<std::string>{"torso", "hip", "knee", "ankle"}));
  EXPECT_EQ(model.bodies[0].joint.type, JointType::floating);
  EXPECT_EQ(model.bodies[0].parent, -1);
  EXPECT_DOUBLE_EQ(model.bodies[0].inertia.mass, 10.0);
  EXPECT_EQ(model.bodies[1].joint.type, JointType::spherical);
  EXPECT_EQ(model.bodies[1].parent, 0);
  EXPECT_EQ(model.nq, 7 + 4 + 1 + 1);
  EXPECT_EQ(model.nv, 6 + 3 + 1 + 1);
  EXPECT_EQ(model.joint_q_index, (std::vector<int>{0, 7, 11, 12}));
  EXPECT_EQ(model.joint_v_index, (std::vector<int>{0, 6, 9, 10}));
  // The welded foot plate is merged into the shank (body 2).
  EXPECT_DOUBLE_EQ(model.bodies[2].inertia.mass, 1.5);
}

// <dyson:limit> sets all four values; a joint with URDF bounds and no <dyson:limit> gets them with
// the default stiffness and damping; a partial <dyson:limit> fills in from the URDF and defaults;
// a continuous joint without <dyson:limit> has no limit.
TEST(UrdfExtension, LimitsAndDefaults) {
  const Model full = load_urdf(robot(kFull), "hopper.urdf");
  const JointLimit& knee = full.bodies[full.find_joint("knee")].joint.limit;
  EXPECT_EQ(knee.lower, -2.5);
  EXPECT_EQ(knee.upper, 0.0);
  EXPECT_EQ(knee.stiffness, 500.0);
  EXPECT_EQ(knee.damping, 5.0);
  EXPECT_FALSE(full.bodies[full.find_joint("ankle")].joint.limit.enabled());

  const Model plain = load_urdf(robot(""), "hopper.urdf");
  const JointLimit& urdf_knee = plain.bodies[plain.find_joint("knee")].joint.limit;
  EXPECT_TRUE(urdf_knee.enabled());
  EXPECT_EQ(urdf_knee.lower, -2.0);
  EXPECT_EQ(urdf_knee.upper, 0.1);
  EXPECT_EQ(urdf_knee.stiffness, 1000.0);
  EXPECT_EQ(urdf_knee.damping, 10.0);

  const Model partial =
      load_urdf(robot("<dyson:limit joint='knee' upper='0'/><dyson:limit joint='ankle' "
                      "lower='-0.5' damping='2'/>"),
                "hopper.urdf");
  const JointLimit& partial_knee = partial.bodies[partial.find_joint("knee")].joint.limit;
  EXPECT_EQ(partial_knee.lower, -2.0);
  EXPECT_EQ(partial_knee.upper, 0.0);
  EXPECT_EQ(partial_knee.stiffness, 1000.0);
  const JointLimit& ankle = partial.bodies[partial.find_joint("ankle")].joint.limit;
  EXPECT_EQ(ankle.lower, -0.5);
  EXPECT_EQ(ankle.upper, std::numeric_limits<double>::infinity());
  EXPECT_EQ(ankle.damping, 2.0);
  EXPECT_TRUE(ankle.enabled());
}

// <dyson:friction> overrides URDF <dynamics damping friction> attribute by attribute, and lands in
// Joint::friction and in joint_damping / joint_friction for every velocity coordinate.
TEST(UrdfExtension, Friction) {
  const Model plain = load_urdf(robot(""), "hopper.urdf");
  const JointFriction& urdf_knee = plain.bodies[plain.find_joint("knee")].joint.friction;
  EXPECT_EQ(urdf_knee.viscous, 0.3);
  EXPECT_EQ(urdf_knee.coulomb, 0.2);

  const Model full = load_urdf(robot(kFull), "hopper.urdf");
  const JointFriction& knee = full.bodies[full.find_joint("knee")].joint.friction;
  EXPECT_EQ(knee.viscous, 0.1);
  EXPECT_EQ(knee.coulomb, 0.5);
  const JointFriction& hip = full.bodies[full.find_joint("hip")].joint.friction;
  EXPECT_EQ(hip.viscous, 0.05);
  EXPECT_EQ(hip.coulomb, 0.0);
  Eigen::VectorXd viscous(11), coulomb(11);
  viscous << 0, 0, 0, 0, 0, 0, 0.05, 0.05, 0.05, 0.1, 0;
  coulomb << 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5, 0;
  EXPECT_TRUE(vectors_near(full.joint_damping, viscous, 0.0));
  EXPECT_TRUE(vectors_near(full.joint_friction, coulomb, 0.0));
}

// A contact on a merged link is moved into its body's coordinates: its world position equals the
// link point placed through the URDF chain (computed here by hand: shank origin, plate offset and
// its 90-degree yaw), in any configuration.
TEST(UrdfExtension, ContactPointsInBodyCoordinates) {
  const Model model = load_urdf(robot(kFull), "hopper.urdf");
  ASSERT_EQ(model.contact_points.size(), 2u);
  const ContactPoint& heel = model.contact_points[0];
  EXPECT_EQ(heel.name, "heel");
  EXPECT_EQ(heel.body, model.find_body("shank"));
  // Plate frame in the shank: origin (0, 0, -0.4), yaw 90 degrees: (x, y, z) -> (-y, x, z).
  EXPECT_TRUE(vectors_near(heel.point, Eigen::Vector3d(0, -0.05, -0.43), 1e-15));
  const ContactPoint& toe = model.contact_points[1];
  EXPECT_EQ(toe.name, "toe_tip");
  EXPECT_EQ(toe.body, model.find_body("toe"));
  EXPECT_TRUE(vectors_near(toe.point, Eigen::Vector3d(0.1, 0, 0), 0.0));

  // With the neutral configuration and the base lifted, the heel sits at z = 1 - 0.2 - 0.4 - 0.43.
  Data data(model);
  Eigen::VectorXd q = neutral_configuration(model);
  q[2] = 1.0;
  forward_kinematics(model, data, q);
  EXPECT_TRUE(vectors_near(point_position(data, heel.body, heel.point),
                           Eigen::Vector3d(0, -0.05, 1.0 - 1.03), 1e-15));
}

// A terrain probe is a named point like a contact point, in body coordinates, and does not
// become a contact point.
TEST(UrdfExtension, ProbesInBodyCoordinates) {
  const Model model = load_urdf(
      robot(std::string(kFull) + "<dyson:probe name='ahead' link='foot_plate' xyz='0.3 0 0'/>"),
      "hopper.urdf");
  ASSERT_EQ(model.probes.size(), 1u);
  EXPECT_EQ(model.contact_points.size(), 2u);
  const ContactPoint& ahead = model.probes[0];
  EXPECT_EQ(ahead.name, "ahead");
  EXPECT_EQ(ahead.body, model.find_body("shank"));
  // Plate frame in the shank: origin (0, 0, -0.4), yaw 90 degrees: (x, y, z) -> (-y, x, z).
  EXPECT_TRUE(vectors_near(ahead.point, Eigen::Vector3d(0, 0.3, -0.4), 1e-15));
}

// The namespace may be bound to any prefix.
TEST(UrdfExtension, AnyPrefix) {
  const Model model = load_urdf(robot("<d:base type='floating'/>", "d"), "hopper.urdf");
  EXPECT_EQ(model.base, BaseType::floating);
}

// Each mistake throws ModelError "<source>:<line>: error: <element>: ..." naming the culprit.
TEST(UrdfExtension, Errors) {
  const struct {
    std::string text, expected;
  } cases[] = {
      // Syntax (parse_urdf_extension).
      {robot("<dyson:bogus/>"), "<dyson:bogus>: unknown element"},
      {robot("<dyson:base type='floating' mass='3'/>"), "unknown attribute 'mass'"},
      {robot("<dyson:base type='wobbly'/>"), "type 'wobbly' is not 'fixed' or 'floating'"},
      {robot("<dyson:base/>"), "<dyson:base>: missing attribute 'type'"},
      {robot("<dyson:base type='floating'/><dyson:base type='fixed'/>"), "repeated"},
      {robot("<dyson:joint name='hip' type='revolute'/>"), "type 'revolute' is not 'spherical'"},
      {robot("<dyson:joint name='hip' type='spherical'/><dyson:joint name='hip' "
             "type='spherical'/>"),
       "repeated for joint 'hip'"},
      {robot("<dyson:limit joint='knee' lower='x'/>"), "attribute 'lower' is not a number"},
      {robot("<dyson:limit joint='knee' lower='1' upper='0'/>"), "lower > upper"},
      {robot("<dyson:limit joint='knee' stiffness='-1'/>"), "'stiffness' must be >= 0"},
      {robot("<dyson:limit joint='knee' stiffness='inf'/>"), "is not a finite number"},
      {robot("<dyson:limit lower='0'/>"), "missing attribute 'joint'"},
      {robot("<dyson:friction joint='knee' viscous='-0.1'/>"), "'viscous' must be >= 0"},
      {robot("<dyson:friction joint='knee' static='1'/>"), "unknown attribute 'static'"},
      {robot("<dyson:contact name='c' link='toe' xyz='1 2'/>"), "must have 3 numbers"},
      {robot("<dyson:contact name='c' link='toe' xyz='1 2 3 4'/>"), "must have 3 numbers"},
      {robot("<dyson:contact link='toe'/>"), "missing attribute 'name'"},
      {robot("<dyson:contact name='c' link='toe'/><dyson:contact name='c' link='thigh'/>"),
       "repeated for contact 'c'"},
      {robot("<dyson:contact name='c' link='toe' xyz='1 two 3'/>"), "'xyz' is not a finite"},
      {robot("<dyson:probe name='p' link='toe' xyz='1 2'/>"), "must have 3 numbers"},
      {robot("<dyson:contact name='c' link='toe'/><dyson:probe name='c' link='thigh'/>"),
       "<dyson:probe>: repeated for probe 'c'"},
      {"<robot name='r' xmlns:dyson='urn:dyson:urdf:2'><link name='a'/></robot>",
       "unsupported Dyson URDF extension version 'urn:dyson:urdf:2'"},
      {"<robot name='r'><dyson:base type='floating'/><link name='a'/></robot>",
       "the prefix 'dyson' is not declared"},
      {"<robot name='r' xmlns:dyson='urn:dyson:urdf:1'><link name='a'><dyson:contact name='c' "
       "link='a'/></link></robot>",
       "must be a direct child of <robot>, not of <link>"},
      {"<robot name='r' xmlns:dyson='urn:dyson:urdf:1'><link name='a' dyson:mass='1'/></robot>",
       "<link>: unknown attribute 'dyson:mass'"},
      // Names and types against the robot (the loader).
      {robot("<dyson:joint name='elbow' type='spherical'/>"), "no joint named 'elbow'"},
      {robot("<dyson:joint name='knee' type='spherical'/>"),
       "joint 'knee' must be declared type=\"fixed\""},
      {robot("<dyson:limit joint='nope' lower='0'/>"), "<dyson:limit>: no joint named 'nope'"},
      {robot("<dyson:limit joint='plate' lower='0'/>"), "limits apply to revolute"},
      {robot("<dyson:joint name='hip' type='spherical'/><dyson:limit joint='hip' lower='0'/>"),
       "limits apply to revolute"},
      {robot("<dyson:limit joint='ankle' stiffness='3'/>"), "joint 'ankle' has no bounds"},
      {robot("<dyson:limit joint='knee' lower='0.5'/>"), "lower 0.500000 > upper 0.100000"},
      {robot("<dyson:friction joint='plate' viscous='1'/>"), "joint 'plate' is fixed"},
      {robot("<dyson:friction joint='nope' viscous='1'/>"), "no joint named 'nope'"},
      {robot("<dyson:contact name='c' link='nope'/>"), "contact 'c': no link named 'nope'"},
      {robot("<dyson:contact name='c' link='torso'/>"), "link 'torso' is welded to the world"},
      {robot("<dyson:probe name='p' link='nope'/>"), "probe 'p': no link named 'nope'"},
      {robot("<dyson:probe name='p' link='torso'/>"), "link 'torso' is welded to the world"},
  };
  for (const auto& c : cases) {
    try {
      load_urdf(c.text, "bad.urdf");
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const ModelError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("bad.urdf:1: error: ", 0), 0u) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
  }
}

// Line numbers point at the offending element.
TEST(UrdfExtension, ErrorLineNumbers) {
  const std::string text =
      "<robot name='r' xmlns:dyson='urn:dyson:urdf:1'>\n<link name='a'/>\n"
      "\n<dyson:limit joint='ghost' lower='0'/>\n</robot>";
  try {
    load_urdf(text, "lines.urdf");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("lines.urdf:4: error: <dyson:limit>: ", 0), 0u)
        << e.what();
  }
}

// The parser alone reports elements as written, in order, with optional fields absent.
TEST(UrdfExtension, ParserKeepsWhatIsWritten) {
  const UrdfExtension ext = parse_urdf_extension(robot(kFull), "hopper.urdf");
  EXPECT_EQ(ext.base, BaseType::floating);
  ASSERT_EQ(ext.ball_joints.size(), 1u);
  EXPECT_EQ(ext.ball_joints[0].joint, "hip");
  ASSERT_EQ(ext.frictions.size(), 2u);
  EXPECT_FALSE(ext.frictions[1].coulomb.has_value());
  ASSERT_EQ(ext.contacts.size(), 2u);
  EXPECT_TRUE(vectors_near(ext.contacts[0].xyz, Eigen::Vector3d(-0.05, 0, -0.03), 0.0));
}

}  // namespace
}  // namespace dyson::dynamics
