#include "dynamics/terrain.hpp"

#include "dynamics/json_position.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

namespace dyson::dynamics {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Twice the signed area: > 0 for a counter-clockwise polygon.
double signed_area2(const std::vector<Eigen::Vector2d>& polygon) {
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    area += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return area;
}

}  // namespace

bool Terrain::Piece::contains(const Eigen::Vector2d& xy) const {
  if ((xy.array() < box_min.array()).any() || (xy.array() > box_max.array()).any()) return false;
  // Inside (or on the boundary of) a counter-clockwise convex polygon: left of every edge.
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    if (cross2(b - a, xy - a) < -1e-12 * (b - a).norm()) return false;
  }
  return true;
}

void Terrain::add_piece(std::string name, std::vector<Eigen::Vector2d> polygon,
                        double height_at_origin, const Eigen::Vector2d& gradient) {
  if (polygon.size() < 3) throw std::invalid_argument("terrain piece '" + name + "': < 3 vertices");
  if (signed_area2(polygon) < 0.0) std::reverse(polygon.begin(), polygon.end());
  const double area2 = signed_area2(polygon);
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d e0 = polygon[(i + 1) % polygon.size()] - polygon[i];
    const Eigen::Vector2d e1 =
        polygon[(i + 2) % polygon.size()] - polygon[(i + 1) % polygon.size()];
    if (cross2(e0, e1) < -1e-12 * e0.norm() * e1.norm()) {
      throw std::invalid_argument("terrain piece '" + name + "': polygon is not convex");
    }
  }
  if (!(area2 > 0.0) || !std::isfinite(height_at_origin) || !gradient.allFinite()) {
    throw std::invalid_argument("terrain piece '" + name + "': degenerate polygon or plane");
  }
  Piece piece;
  piece.name = std::move(name);
  piece.box_min = piece.box_max = polygon.front();
  for (const Eigen::Vector2d& p : polygon) {
    piece.box_min = piece.box_min.cwiseMin(p);
    piece.box_max = piece.box_max.cwiseMax(p);
  }
  piece.polygon = std::move(polygon);
  piece.height_at_origin = height_at_origin;
  piece.gradient = gradient;
  pieces_.push_back(std::move(piece));
}

void Terrain::add_ramp(const Ramp& ramp) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("ramp '" + ramp.name + "': " + what);
  };
  if (!(ramp.width > 0.0)) fail("width must be positive");
  if (!(ramp.rise > 0.0)) fail("rise must be positive");
  if (!(ramp.up_length >= 0.0 && ramp.top_length >= 0.0 && ramp.down_length >= 0.0)) {
    fail("lengths must not be negative");
  }
  if (ramp.up_length + ramp.top_length + ramp.down_length <= 0.0) fail("all lengths are zero");
  const Eigen::Vector2d along(std::cos(ramp.heading), std::sin(ramp.heading));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d half = 0.5 * ramp.width * across;
  // The rectangle s in [s0, s1] along the heading, and the plane z = z0 + slope (s - s0).
  const auto add = [&](const char* part, double s0, double s1, double z0, double slope) {
    if (s1 <= s0) return;
    const Eigen::Vector2d a = ramp.start + s0 * along, b = ramp.start + s1 * along;
    const Eigen::Vector2d gradient = slope * along;
    add_piece(ramp.name + "." + part, {a - half, b - half, b + half, a + half},
              z0 - gradient.dot(a), gradient);
  };
  const double s1 = ramp.up_length, s2 = s1 + ramp.top_length, s3 = s2 + ramp.down_length;
  add("up", 0.0, s1, 0.0, s1 > 0.0 ? ramp.rise / ramp.up_length : 0.0);
  add("top", s1, s2, ramp.rise, 0.0);
  add("down", s2, s3, ramp.rise, s3 > s2 ? -ramp.rise / ramp.down_length : 0.0);
}

void Terrain::surface_at(double x, double y, double& height, Eigen::Vector2d& gradient) const {
  const Eigen::Vector2d xy(x, y);
  height = 0.0;
  gradient.setZero();
  for (const Piece& piece : pieces_) {
    if (!piece.contains(xy)) continue;
    const double h = piece.height(xy);
    if (h > height) {
      height = h;
      gradient = piece.gradient;
    }
  }
}

double Terrain::height(double x, double y) const {
  double h;
  Eigen::Vector2d g;
  surface_at(x, y, h, g);
  return h;
}

Eigen::Vector3d Terrain::normal(double x, double y) const {
  double h;
  Eigen::Vector2d g;
  surface_at(x, y, h, g);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

double Terrain::slope_along(double x, double y, const Eigen::Vector2d& direction) const {
  double h;
  Eigen::Vector2d g;
  surface_at(x, y, h, g);
  return std::atan(g.dot(direction.normalized()));
}

SurfaceContact Terrain::contact(const Eigen::Vector3d& point) const {
  double h;
  Eigen::Vector2d g;
  surface_at(point.x(), point.y(), h, g);
  SurfaceContact c;
  c.normal = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
  // The plane through (x, y, h) with unit normal n: signed distance of p is (z - h) n_z.
  c.depth = (h - point.z()) * c.normal.z();
  c.surface_point = point + c.depth * c.normal;
  return c;
}

// --- JSON loading ---------------------------------------------------------------------------

namespace {

using nlohmann::json;

class TerrainReader {
 public:
  explicit TerrainReader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw TerrainError(std::string(source_) + ": error: " + field + ": " + what);
  }

  void check_keys(const json& object, const std::string& field,
                  std::initializer_list<const char*> known) const {
    if (!object.is_object()) fail(field, "expected an object, got " + type_of(object));
    for (const auto& item : object.items()) {
      // A named reference, not a structured binding: clang 14 cannot capture bindings in lambdas.
      const std::string& key = item.key();
      if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) ==
          known.end()) {
        std::string list;
        for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
        fail(join(field, key), "unknown field (known: " + list + ")");
      }
    }
  }

  // object[key] as a finite number if present (else `fallback`), checked against `minimum`.
  double number(const json& object, const std::string& field, const char* key, double fallback,
                double minimum, bool strict = false) const {
    const auto found = object.find(key);
    if (found == object.end()) return fallback;
    const std::string name = join(field, key);
    if (!found->is_number()) fail(name, "expected a number, got " + type_of(*found));
    const double value = found->get<double>();
    if (!std::isfinite(value)) fail(name, "must be finite");
    if (strict ? !(value > minimum) : !(value >= minimum)) {
      std::ostringstream text;
      text << (strict ? "must be greater than " : "must be at least ") << minimum << ", got "
           << value;
      fail(name, text.str());
    }
    return value;
  }

  static std::string join(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }
  static std::string type_of(const json& value) { return value.type_name(); }

 private:
  std::string_view source_;
};

// The documented limits (terrain.hpp), which keep every vertex, height and normal finite.
void check_ramp_limits(const TerrainReader& r, const std::string& field, const Ramp& ramp) {
  const auto within = [&](const std::string& name, double value) {
    if (std::abs(value) > kTerrainMaxExtent) {
      std::ostringstream text;
      text << "must be at most " << kTerrainMaxExtent << " m in size, got " << value;
      r.fail(field + "." + name, text.str());
    }
  };
  within("start", ramp.start.x());
  within("start", ramp.start.y());
  within("width", ramp.width);
  within("rise", ramp.rise);
  within("up_length", ramp.up_length);
  within("top_length", ramp.top_length);
  within("down_length", ramp.down_length);
  for (const auto& [name, length] :
       {std::pair{"up_length", ramp.up_length}, std::pair{"down_length", ramp.down_length}}) {
    if (length > 0.0 && ramp.rise > kTerrainMaxSlope * length) {
      std::ostringstream text;
      text << "a slope rising " << ramp.rise << " m over " << length
           << " m is steeper than the limit " << kTerrainMaxSlope
           << " (a length of 0 makes a vertical side)";
      r.fail(field + "." + name, text.str());
    }
  }
}

}  // namespace

Terrain load_terrain(std::string_view json_text, std::string_view source_name) {
  json document;
  try {
    document = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    throw TerrainError(std::string(source_name) + ":" + json_line_col(json_text, e.byte) +
                       ": error: " + e.what());
  } catch (const json::out_of_range& e) {
    // A number beyond a double's range ("1e400"): the parser reports no position for it.
    throw TerrainError(std::string(source_name) + ": error: " + e.what());
  }
  const TerrainReader r(source_name);
  r.check_keys(document, "", {"ground", "ramps"});
  Terrain terrain;
  if (const auto ground = document.find("ground"); ground != document.end()) {
    r.check_keys(*ground, "ground",
                 {"gravity", "normal_stiffness", "normal_damping", "planar_stiffness",
                  "planar_damping", "static_friction", "kinetic_friction"});
    const double inf = std::numeric_limits<double>::infinity();
    ContactParameters& p = terrain.ground;
    terrain.gravity = r.number(*ground, "ground", "gravity", terrain.gravity, -inf);
    p.normal_stiffness = r.number(*ground, "ground", "normal_stiffness", p.normal_stiffness, 0.0);
    p.normal_damping = r.number(*ground, "ground", "normal_damping", p.normal_damping, 0.0);
    p.planar_stiffness = r.number(*ground, "ground", "planar_stiffness", p.planar_stiffness, 0.0);
    p.planar_damping = r.number(*ground, "ground", "planar_damping", p.planar_damping, 0.0);
    p.static_friction = r.number(*ground, "ground", "static_friction", p.static_friction, 0.0);
    p.kinetic_friction = r.number(*ground, "ground", "kinetic_friction", p.kinetic_friction, 0.0);
    if (p.kinetic_friction > p.static_friction) {
      r.fail("ground.kinetic_friction",
             "must not exceed static_friction (" + std::to_string(p.static_friction) + ")");
    }
  }
  if (const auto ramps = document.find("ramps"); ramps != document.end()) {
    if (!ramps->is_array())
      r.fail("ramps", "expected an array, got " + std::string(ramps->type_name()));
    for (std::size_t i = 0; i < ramps->size(); ++i) {
      const json& item = (*ramps)[i];
      const std::string field = "ramps[" + std::to_string(i) + "]";
      r.check_keys(item, field,
                   {"name", "start", "heading_deg", "width", "rise", "up_length", "top_length",
                    "down_length"});
      Ramp ramp;
      ramp.name = field;
      if (const auto name = item.find("name"); name != item.end()) {
        if (!name->is_string()) r.fail(field + ".name", "expected a string");
        ramp.name = name->get<std::string>();
      }
      const auto start = item.find("start");
      if (start == item.end()) r.fail(field + ".start", "missing ([x, y] in m)");
      if (!start->is_array() || start->size() != 2 || !(*start)[0].is_number() ||
          !(*start)[1].is_number()) {
        r.fail(field + ".start", "expected [x, y], two numbers");
      }
      ramp.start = {(*start)[0].get<double>(), (*start)[1].get<double>()};
      if (!ramp.start.allFinite()) r.fail(field + ".start", "must be finite");
      const double inf = std::numeric_limits<double>::infinity();
      ramp.heading = r.number(item, field, "heading_deg", 0.0, -inf) * std::numbers::pi / 180.0;
      ramp.width = r.number(item, field, "width", ramp.width, 0.0, true);
      ramp.rise = r.number(item, field, "rise", ramp.rise, 0.0, true);
      ramp.up_length = r.number(item, field, "up_length", ramp.up_length, 0.0);
      ramp.top_length = r.number(item, field, "top_length", ramp.top_length, 0.0);
      ramp.down_length = r.number(item, field, "down_length", ramp.down_length, 0.0);
      if (ramp.up_length + ramp.top_length + ramp.down_length <= 0.0) {
        r.fail(field, "up_length, top_length and down_length are all zero");
      }
      check_ramp_limits(r, field, ramp);
      try {
        terrain.add_ramp(ramp);
      } catch (const std::invalid_argument& e) {
        r.fail(field, e.what());  // a ramp too thin or too short to have an area
      }
    }
  }
  return terrain;
}

Terrain load_terrain_file(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw TerrainError(path.string() + ": error: cannot open the terrain file");
  std::ostringstream text;
  text << file.rdbuf();
  return load_terrain(text.str(), path.string());
}

}  // namespace dyson::dynamics
