// Terrain: heights, normals and slopes of the ground and ramps, penetration, and the JSON loader.
#include "dynamics/terrain.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace dyson::dynamics {
namespace {

Ramp test_ramp() {
  Ramp ramp;
  ramp.name = "ramp";
  ramp.start = {2.0, 0.0};
  ramp.heading = 0.0;
  ramp.width = 2.0;
  ramp.rise = 0.3;
  ramp.up_length = 3.0;
  ramp.top_length = 2.0;
  ramp.down_length = 1.5;
  return ramp;
}

std::string load_error(const std::string& json) {
  try {
    load_terrain(json, "course.json");
  } catch (const TerrainError& e) {
    return e.what();
  }
  return "no error";
}

// The default terrain is the flat ground z = 0 with table 7.1's constants.
TEST(Terrain, DefaultIsFlatGroundWithTable71Constants) {
  const Terrain terrain;
  EXPECT_EQ(terrain.height(3.0, -7.0), 0.0);
  EXPECT_EQ(terrain.normal(1.0, 1.0), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(terrain.ground.normal_stiffness, 10000.0);
  EXPECT_EQ(terrain.ground.normal_damping, 250.0);
  EXPECT_EQ(terrain.ground.planar_stiffness, 0.0);
  EXPECT_EQ(terrain.ground.planar_damping, 250.0);
  EXPECT_EQ(terrain.ground.static_friction, 2.5);
  EXPECT_EQ(terrain.ground.kinetic_friction, 1.8);
  EXPECT_EQ(terrain.gravity, 9.81);
}

// A ramp's profile rises linearly, stays flat, falls linearly, and is continuous at every seam.
TEST(Terrain, RampProfileIsPiecewiseLinearAndContinuous) {
  Terrain terrain;
  terrain.add_ramp(test_ramp());
  EXPECT_EQ(terrain.num_pieces(), 3);
  EXPECT_NEAR(terrain.height(1.9, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(terrain.height(3.5, 0.5), 0.15, 1e-12);   // half way up
  EXPECT_NEAR(terrain.height(6.0, -0.9), 0.3, 1e-12);   // plateau
  EXPECT_NEAR(terrain.height(7.75, 0.0), 0.15, 1e-12);  // half way down
  EXPECT_NEAR(terrain.height(3.5, 1.1), 0.0, 1e-15);    // beside the ramp
  for (double seam : {2.0, 5.0, 7.0, 8.5}) {
    EXPECT_NEAR(terrain.height(seam - 1e-9, 0.0), terrain.height(seam + 1e-9, 0.0), 1e-8) << seam;
  }
}

// Slopes: atan(rise / length) up, zero on top, negative down; sideways zero; normals are unit and
// perpendicular to the surface.
TEST(Terrain, SlopesAndNormals) {
  Terrain terrain;
  terrain.add_ramp(test_ramp());
  const double up = std::atan(0.3 / 3.0), down = -std::atan(0.3 / 1.5);
  EXPECT_NEAR(terrain.slope_along(3.0, 0.0, {1.0, 0.0}), up, 1e-14);
  EXPECT_NEAR(terrain.slope_along(3.0, 0.0, {-2.0, 0.0}), -up, 1e-14);
  EXPECT_NEAR(terrain.slope_along(3.0, 0.0, {0.0, 1.0}), 0.0, 1e-14);
  EXPECT_NEAR(terrain.slope_along(6.0, 0.0, {1.0, 0.0}), 0.0, 1e-14);
  EXPECT_NEAR(terrain.slope_along(8.0, 0.0, {1.0, 0.0}), down, 1e-14);
  // Along a diagonal the ascent angle is atan(gradient . d).
  EXPECT_NEAR(terrain.slope_along(3.0, 0.0, {1.0, 1.0}), std::atan(0.1 / std::sqrt(2.0)), 1e-14);
  const Eigen::Vector3d n = terrain.normal(3.0, 0.2);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  EXPECT_NEAR(n.dot(Eigen::Vector3d(1.0, 0.0, 0.1)), 0.0, 1e-15);  // along the up slope
  EXPECT_NEAR(n.dot(Eigen::Vector3d::UnitY()), 0.0, 1e-15);
}

// A rotated ramp: heading 90 degrees rises along +y.
TEST(Terrain, RotatedRampRisesAlongItsHeading) {
  Terrain terrain;
  Ramp ramp = test_ramp();
  ramp.start = {0.0, 0.0};
  ramp.heading = std::numbers::pi / 2.0;
  terrain.add_ramp(ramp);
  EXPECT_NEAR(terrain.height(0.0, 1.5), 0.15, 1e-12);
  EXPECT_NEAR(terrain.height(1.5, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(terrain.slope_along(0.5, 1.0, {0.0, 1.0}), std::atan(0.1), 1e-14);
}

// Penetration is the distance to the plane along its normal, and the projection lies on it.
TEST(Terrain, ContactDepthIsDistanceAlongTheNormal) {
  Terrain terrain;
  terrain.add_ramp(test_ramp());
  const Eigen::Vector3d p(3.5, 0.0, 0.1);  // surface at 0.15
  const SurfaceContact c = terrain.contact(p);
  const double slope = std::atan(0.1);
  EXPECT_NEAR(c.depth, 0.05 * std::cos(slope), 1e-14);
  EXPECT_NEAR(terrain.height(c.surface_point.x(), c.surface_point.y()), c.surface_point.z(), 1e-14);
  EXPECT_NEAR((p - c.surface_point).cross(c.normal).norm(), 0.0, 1e-15);
  EXPECT_LT(terrain.contact({0.0, 0.0, 0.01}).depth, 0.0);  // above the ground: negative
  EXPECT_NEAR(terrain.contact({0.0, 0.0, -0.01}).depth, 0.01, 1e-15);
}

// A terrain file fills the constants and the ramps; omitted constants keep table 7.1's values.
TEST(TerrainFile, LoadsGroundAndRamps) {
  const Terrain terrain = load_terrain(R"({
    "ground": {"gravity": 9.8, "planar_stiffness": 5000, "kinetic_friction": 0.5},
    "ramps": [{"name": "r", "start": [2, 0], "width": 2, "rise": 0.3,
               "up_length": 3, "top_length": 2, "down_length": 1.5}]
  })",
                                       "course.json");
  EXPECT_EQ(terrain.gravity, 9.8);
  EXPECT_EQ(terrain.ground.planar_stiffness, 5000.0);
  EXPECT_EQ(terrain.ground.kinetic_friction, 0.5);
  EXPECT_EQ(terrain.ground.normal_stiffness, 10000.0);
  EXPECT_NEAR(terrain.height(6.0, 0.0), 0.3, 1e-12);
}

// Errors name the file and the field and say what is wrong.
TEST(TerrainFile, ErrorsNameFileAndField) {
  EXPECT_EQ(load_error(R"({"ramps": [{"start": [0, 0], "width": -2}]})"),
            "course.json: error: ramps[0].width: must be greater than 0, got -2");
  EXPECT_EQ(load_error(R"({"ground": {"normal_stifness": 1}})"),
            "course.json: error: ground.normal_stifness: unknown field (known: gravity, "
            "normal_stiffness, normal_damping, planar_stiffness, planar_damping, static_friction, "
            "kinetic_friction)");
  EXPECT_EQ(load_error(R"({"ground": {"static_friction": 1, "kinetic_friction": 2}})"),
            "course.json: error: ground.kinetic_friction: must not exceed static_friction "
            "(1.000000)");
  EXPECT_EQ(load_error(R"({"ramps": [{"width": 2}]})"),
            "course.json: error: ramps[0].start: missing ([x, y] in m)");
  EXPECT_EQ(load_error(R"({"ramps": [{"start": [0, 0], "rise": "high"}]})"),
            "course.json: error: ramps[0].rise: expected a number, got string");
  EXPECT_EQ(load_error(R"({"ramps": {}})"),
            "course.json: error: ramps: expected an array, got object");
  const std::string parse = load_error("{\n  \"ground\": {,}\n}");
  EXPECT_EQ(parse.rfind("course.json:2:", 0), 0u) << parse;
}

// A number too large for a double is a TerrainError naming it, not nlohmann's out_of_range
// escaping (found by tests/fuzz/terrain_fuzz.cpp).
TEST(TerrainFile, NumberBeyondADoubleIsAnError) {
  EXPECT_EQ(load_error(R"({"ground": {"gravity": 1e400}})"),
            "course.json: error: [json.exception.out_of_range.406] number overflow parsing "
            "'1e400'");
}

// Ramps too thin to have an area, too large for doubles or too steep for a finite normal are
// TerrainErrors naming the ramp's field, not std::invalid_argument escaping or a terrain whose
// queries give infinities (found with tests/fuzz/terrain_fuzz.cpp).
TEST(TerrainFile, DegenerateHugeAndSteepRampsAreErrors) {
  EXPECT_EQ(load_error(R"({"ramps": [{"start": [0, 0], "width": 1e-200, "rise": 1e-200,
                                      "up_length": 1e-200, "top_length": 0,
                                      "down_length": 0}]})"),
            "course.json: error: ramps[0]: terrain piece 'ramps[0].up': degenerate polygon or "
            "plane");
  EXPECT_EQ(load_error(R"({"ramps": [{"start": [1e300, 0]}]})"),
            "course.json: error: ramps[0].start: must be at most 1e+06 m in size, got 1e+300");
  EXPECT_EQ(load_error(R"({"ramps": [{"start": [0, 0], "width": 1e7}]})"),
            "course.json: error: ramps[0].width: must be at most 1e+06 m in size, got 1e+07");
  EXPECT_EQ(load_error(R"({"ramps": [{"start": [0, 0], "rise": 1, "up_length": 1e-7}]})"),
            "course.json: error: ramps[0].up_length: a slope rising 1 m over 1e-07 m is steeper "
            "than the limit 1e+06 (a length of 0 makes a vertical side)");
  // At the limits a ramp loads and its surface is finite.
  const Terrain steep = load_terrain(
      R"({"ramps": [{"start": [-1e5, 0], "width": 1e6, "rise": 1, "up_length": 2e-6}]})", "c.json");
  const Eigen::Vector3d normal = steep.normal(-1e5 + 1e-6, 0.0);
  EXPECT_NEAR(normal.norm(), 1.0, 1e-12);
  EXPECT_LT(normal.z(), 1e-5);  // the slope was found: nearly horizontal normal
}

}  // namespace
}  // namespace dyson::dynamics
