// The plant's measured sensors against hand-computed values: a floating box posed and moved by
// the same helper generated code uses (floating_base_state), on flat ground and on a ramp; its
// contact forces at rest; a ball joint's rotation vector.
#include "runtime/plant/plant_model.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/terrain.hpp"
#include "runtime/dnd_math.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::plant {
namespace {

// A floating 0.2 m cube with four bottom-corner contacts, and an arm on a ball joint.
constexpr char kUrdf[] = R"(<robot name="box" xmlns:dyson="urn:dyson:urdf:1">
  <dyson:base type="floating"/>
  <link name="box">
    <inertial><mass value="10"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="ball" type="fixed">
    <parent link="box"/><child link="arm"/><origin xyz="0 0 0.1"/>
  </joint>
  <dyson:joint name="ball" type="spherical"/>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <dyson:contact name="c1" link="box" xyz="0.1 0.1 -0.1"/>
  <dyson:contact name="c2" link="box" xyz="0.1 -0.1 -0.1"/>
  <dyson:contact name="c3" link="box" xyz="-0.1 0.1 -0.1"/>
  <dyson:contact name="c4" link="box" xyz="-0.1 -0.1 -0.1"/>
</robot>)";

constexpr int kNq = 7 + 4, kNv = 6 + 3;

struct Measured {
  std::vector<MeasurementRequest> requests;
  std::unique_ptr<PlantModel> plant;
  std::vector<double> q = std::vector<double>(kNq, 0.0), v = std::vector<double>(kNv, 0.0);

  Measured(std::vector<MeasurementRequest> r, const dynamics::Terrain& terrain = {})
      : requests(std::move(r)) {
    PlantDescription description{"robot", "box.urdf", kUrdf, kNq, kNv};
    description.measurements = requests.data();
    description.num_measurements = requests.size();
    plant = load_plant_model(description, terrain);
    q[7] = 1.0;  // the ball joint at the identity
  }
  void pose(double x, double y, double z, double roll, double pitch, double yaw, double vx = 0,
            double vy = 0, double vz = 0) {
    floating_base_state(x, y, z, roll, pitch, yaw, vx, vy, vz, q.data(), v.data());
  }
  std::vector<double> values() {
    std::vector<double> out(requests.size(), -99.0);
    plant->measure(q.data(), v.data(), out.data());
    return out;
  }
};

// Position, Z-Y-X Euler angles and world velocity read back what the pose was built from.
TEST(PlantSensors, LinkPoseAndVelocityInWorldCoordinates) {
  Measured m({{"box", "x"},
              {"box", "y"},
              {"box", "z"},
              {"box", "roll"},
              {"box", "pitch"},
              {"box", "yaw"},
              {"box", "vx"},
              {"box", "vy"},
              {"box", "vz"}});
  ASSERT_EQ(m.plant->num_measurements(), 9u);
  m.pose(1.0, 2.0, 3.0, 0.1, -0.2, 2.5, 0.5, -0.4, 0.3);
  const auto out = m.values();
  const double expected[] = {1.0, 2.0, 3.0, 0.1, -0.2, 2.5, 0.5, -0.4, 0.3};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(out[i], expected[i], 1e-12) << m.requests[i].quantity;
}

// A body-frame angular velocity about the box's own x axis, yawed by 90 degrees, is a world-frame
// rotation about y.
TEST(PlantSensors, AngularVelocityInWorldCoordinates) {
  Measured m({{"box", "wx"}, {"box", "wy"}, {"box", "wz"}});
  m.pose(0, 0, 1, 0, 0, std::numbers::pi / 2);
  m.v[0] = 2.0;
  const auto out = m.values();
  EXPECT_NEAR(out[0], 0.0, 1e-12);
  EXPECT_NEAR(out[1], 2.0, 1e-12);
  EXPECT_NEAR(out[2], 0.0, 1e-12);
}

// Over a ramp rising 0.5 m along x in 2 m: height above the slope and its angle, along x, along
// y (flat across) and along the heading.
TEST(PlantSensors, HeightAndSlopeOfTheTerrainUnderTheLink) {
  dynamics::Terrain terrain;
  dynamics::Ramp ramp;
  ramp.start = {0.0, 0.0};
  ramp.width = 4.0;
  ramp.rise = 0.5;
  ramp.up_length = 2.0;
  ramp.top_length = 1.0;
  ramp.down_length = 2.0;
  terrain.add_ramp(ramp);
  Measured m({{"box", "height"}, {"box", "slope_x"}, {"box", "slope_y"}, {"box", "slope_forward"}},
             terrain);
  m.pose(1.0, 0.0, 1.0, 0, 0, 0);
  auto out = m.values();
  EXPECT_NEAR(out[0], 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(out[1], std::atan(0.25), 1e-12);
  EXPECT_NEAR(out[2], 0.0, 1e-12);
  EXPECT_NEAR(out[3], std::atan(0.25), 1e-12);
  m.pose(1.0, 0.0, 1.0, 0, 0, std::numbers::pi);  // facing downhill
  out = m.values();
  EXPECT_NEAR(out[3], -std::atan(0.25), 1e-12);
  m.pose(4.0, 0.0, 1.0, 0, 0, 0);  // on the down slope
  out = m.values();
  EXPECT_NEAR(out[0], 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(out[1], -std::atan(0.25), 1e-12);
}

// Sunk 1 mm into the ground at rest, each corner pushes k_n * 1 mm up; the link sums them.
TEST(PlantSensors, ContactStateAndForces) {
  Measured m({{"box", "contact"}, {"box", "fz"}, {"c1", "contact"}, {"c1", "fz"}, {"c1", "fx"}});
  m.pose(0, 0, 0.099, 0, 0, 0);
  auto out = m.values();
  const double k = dynamics::ContactParameters{}.normal_stiffness;
  EXPECT_EQ(out[0], 1.0);
  EXPECT_NEAR(out[1], 4.0 * k * 0.001, 1e-9);
  EXPECT_EQ(out[2], 1.0);
  EXPECT_NEAR(out[3], k * 0.001, 1e-9);
  EXPECT_NEAR(out[4], 0.0, 1e-12);
  m.pose(0, 0, 0.2, 0, 0, 0);  // in the air
  out = m.values();
  for (double value : out) EXPECT_EQ(value, 0.0);
}

// The ball joint's rotation vector: a 0.3 rad turn about x, then 0.4 rad about z, and the
// opposite quaternion (the same rotation) reads the same.
TEST(PlantSensors, BallJointRotationVector) {
  Measured m({{"ball", "angle_x"}, {"ball", "angle_y"}, {"ball", "angle_z"}});
  m.pose(0, 0, 1, 0, 0, 0);
  m.q[7] = std::cos(0.15);
  m.q[8] = std::sin(0.15);
  auto out = m.values();
  EXPECT_NEAR(out[0], 0.3, 1e-12);
  EXPECT_NEAR(out[1], 0.0, 1e-12);
  EXPECT_NEAR(out[2], 0.0, 1e-12);
  m.q[7] = -std::cos(0.2);
  m.q[8] = 0.0;
  m.q[10] = -std::sin(0.2);
  out = m.values();
  EXPECT_NEAR(out[2], 0.4, 1e-12);
}

// A name the model lacks is refused when the plant loads, naming the target and quantity.
TEST(PlantSensors, UnknownTargetIsRefused) {
  const std::vector<MeasurementRequest> requests{{"wheel", "x"}};
  PlantDescription description{"robot", "box.urdf", kUrdf, kNq, kNv};
  description.measurements = requests.data();
  description.num_measurements = requests.size();
  try {
    load_plant_model(description);
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("'wheel' with a sensor 'x'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dyson::runtime::plant
