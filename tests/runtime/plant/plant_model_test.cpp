// The rigid-body plant: a URDF robot with contact points lands on the default ground (table 7.1)
// through PlantModel's forward_dynamics/end_step seam, and its anchors reset between runs.
#include "runtime/plant/plant_model.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/terrain.hpp"

namespace dyson::runtime::plant {
namespace {

// A 10 kg floating box, 0.1 m high, with four bottom-corner contact points.
constexpr char kBoxUrdf[] = R"(<robot name="box" xmlns:dyson="urn:dyson:urdf:1">
  <link name="box">
    <inertial><mass value="10"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <dyson:base type="floating"/>
  <dyson:contact name="c1" link="box" xyz="0.1 0.1 -0.05"/>
  <dyson:contact name="c2" link="box" xyz="0.1 -0.1 -0.05"/>
  <dyson:contact name="c3" link="box" xyz="-0.1 0.1 -0.05"/>
  <dyson:contact name="c4" link="box" xyz="-0.1 -0.1 -0.05"/>
</robot>)";

// Semi-implicit Euler through the seam, committing the contact state after each step.
void simulate(PlantModel& plant, std::vector<double>& q, std::vector<double>& v, double duration) {
  const double dt = 1e-3;
  std::vector<double> tau(v.size()), qdd(v.size()), qdot(q.size());
  plant.reset_discrete_state(q.data(), v.data());
  for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
    std::fill(tau.begin(), tau.end(), 0.0);
    plant.forward_dynamics(q.data(), v.data(), tau.data(), qdd.data());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt * qdd[i];
    plant.position_derivative(q.data(), v.data(), qdot.data());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += dt * qdot[i];
    plant.end_step(q.data(), v.data());
  }
}

// Dropped from 5 cm, the box comes to rest m g / (4 k_n) deep in the default ground.
TEST(PlantModel, RobotWithContactPointsLandsOnTheDefaultGround) {
  const PlantDescription description{"robot", "box.urdf", kBoxUrdf, 7, 6};
  const std::unique_ptr<PlantModel> plant = load_plant_model(description);
  std::vector<double> q{0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0}, v(6, 0.0);
  simulate(*plant, q, v, 2.0);
  const double sink = 10.0 * 9.81 / (4.0 * 10000.0);
  EXPECT_NEAR(0.05 - q[2], sink, 1e-6 * sink);
  EXPECT_NEAR(v[5], 0.0, 1e-9);
}

// A terrain given to the loader supplies gravity and the ground constants.
TEST(PlantModel, TerrainGivesGravityAndGroundConstants) {
  const PlantDescription description{"robot", "box.urdf", kBoxUrdf, 7, 6};
  dynamics::Terrain terrain;
  terrain.gravity = 1.62;
  terrain.ground.normal_stiffness = 5000.0;
  const std::unique_ptr<PlantModel> plant = load_plant_model(description, terrain);
  std::vector<double> q{0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0}, v(6, 0.0);
  simulate(*plant, q, v, 3.0);
  const double sink = 10.0 * 1.62 / (4.0 * 5000.0);
  EXPECT_NEAR(0.05 - q[2], sink, 1e-6 * sink);
}

}  // namespace
}  // namespace dyson::runtime::plant
