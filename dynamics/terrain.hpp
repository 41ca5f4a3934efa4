// The terrain the robots stand on: the ground plane z = 0 plus planar pieces (ramps), as a
// piecewise-planar height field z = height(x, y) (thesis section 7.5: the hopper's course goes
// up and down a ramp). Each piece is a convex polygon in x-y carrying a plane
// z = h0 + gradient . (x, y); where pieces overlap the highest wins, and everywhere else the
// ground plane z = 0 is the surface. Ramps have vertical sides, which are not collision surfaces:
// a point is always tested against the piece under it.
//
// Terrain also carries the ground's contact constants and gravity (table 7.1), so that one file
// describes the environment.
//
// JSON format (load_terrain; every field optional, unknown fields are errors):
//   {
//     "ground": {                      // table 7.1; these are the defaults
//       "gravity": 9.81,               // m/s^2, downward along -z
//       "normal_stiffness": 10000,     // k_n, N/m
//       "normal_damping": 250,         // d_n, Ns/m
//       "planar_stiffness": 0,         // k_p, N/m
//       "planar_damping": 250,         // d_p, Ns/m
//       "static_friction": 2.5,        // mu_s
//       "kinetic_friction": 1.8        // mu_k, at most mu_s
//     },
//     "ramps": [{
//       "name": "ramp",                // for messages; default "ramps[i]"
//       "start": [2.0, 0.0],           // x, y of the middle of the up slope's foot, m
//       "heading_deg": 0,              // direction of ascent, degrees from +x towards +y
//       "width": 2.0,                  // across the heading, m (> 0)
//       "rise": 0.3,                   // plateau height, m (> 0)
//       "up_length": 3.0,              // horizontal lengths along the heading, m (>= 0,
//       "top_length": 2.0,             //   and not all zero): up slope, plateau, down slope
//       "down_length": 3.0
//     }]
//   }
// Limits: a ramp's start coordinates, width, rise and total length are at most
// kTerrainMaxExtent (1e6 m) in magnitude, and its slopes (rise over up_length or down_length)
// at most kTerrainMaxSlope (1e6; a length of 0 is a vertical side), so that every vertex, height
// and normal is finite.
// Errors throw TerrainError "<source>: error: <field>: <what>", e.g.
// "course.json: error: ramps[1].width: must be positive, got -2"; malformed JSON reads
// "<source>:<line>:<col>: error: <parser message>".
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics/contact_parameters.hpp"

namespace dyson::dynamics {

inline constexpr double kTerrainMaxExtent = 1e6;  // m
inline constexpr double kTerrainMaxSlope = 1e6;   // rise over run

class TerrainError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A ramp: up slope, plateau, down slope along `heading`, each a rectangle `width` wide.
struct Ramp {
  std::string name = "ramp";
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double heading = 0.0;  // radians from +x towards +y
  double width = 1.0;
  double rise = 0.1;
  double up_length = 1.0;
  double top_length = 1.0;
  double down_length = 1.0;
};

// The surface under (or near) a world point, in the contact frame of the piece under it.
struct SurfaceContact {
  double depth = 0.0;  // penetration along the normal: > 0 inside the terrain
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();        // unit, pointing out of the terrain
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();  // the point's projection on the plane
};

class Terrain {
 public:
  // The ground plane z = 0 alone, with table 7.1's constants and gravity 9.81.
  Terrain() = default;

  // A convex polygon (>= 3 vertices, either orientation, in x-y) carrying the plane
  // z = height_at_origin + gradient . (x, y). Throws std::invalid_argument if the polygon is not
  // convex or degenerate.
  void add_piece(std::string name, std::vector<Eigen::Vector2d> polygon, double height_at_origin,
                 const Eigen::Vector2d& gradient);
  // Up to three pieces (zero-length parts are skipped). Throws std::invalid_argument for a
  // non-positive width or rise, a negative length, or all lengths zero.
  void add_ramp(const Ramp& ramp);

  // Surface height at (x, y): the highest piece containing the point, else 0.
  double height(double x, double y) const;
  // Unit surface normal at (x, y) (of the piece that height() uses).
  Eigen::Vector3d normal(double x, double y) const;
  // The surface's angle of ascent along a horizontal direction (need not be unit; non-zero):
  // atan(gradient . d / |d|), radians, positive uphill. Sensor s_9 ("slope of ground just in
  // front") and the hopper's "slope under the foot along x and y" are this at chosen points.
  double slope_along(double x, double y, const Eigen::Vector2d& direction) const;
  // Depth, normal and surface projection of a world point against the piece under it. For a
  // plane with unit normal n through the surface point above p, depth = (height(x, y) - z) n_z.
  SurfaceContact contact(const Eigen::Vector3d& point) const;

  int num_pieces() const { return static_cast<int>(pieces_.size()); }

  ContactParameters ground;  // table 7.1 defaults
  double gravity = 9.81;     // m/s^2 along -z

  // A planar piece as add_piece() stored it (recordings draw them).
  struct Piece {
    std::string name;
    std::vector<Eigen::Vector2d> polygon;  // convex, counter-clockwise
    Eigen::Vector2d box_min, box_max;
    double height_at_origin = 0.0;
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    bool contains(const Eigen::Vector2d& xy) const;
    double height(const Eigen::Vector2d& xy) const { return height_at_origin + gradient.dot(xy); }
  };
  const std::vector<Piece>& pieces() const { return pieces_; }

 private:
  // The gradient of the surface at (x, y) and its height.
  void surface_at(double x, double y, double& height, Eigen::Vector2d& gradient) const;

  std::vector<Piece> pieces_;
};

// Parses the JSON format above. Throws TerrainError.
Terrain load_terrain(std::string_view json_text, std::string_view source_name);
// Reads the file and calls load_terrain with the path as the source name.
Terrain load_terrain_file(const std::filesystem::path& path);

}  // namespace dyson::dynamics
