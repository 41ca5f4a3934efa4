// Fuzz target: any bytes as a terrain file, through load_terrain() as `dyson build` and the
// simulators call it, then the queries a simulation makes of the terrain (height, normal, slope,
// contact) at the origin, at each piece's vertices and between them. A bad file must come out as
// a TerrainError (what the compiler reports as the user's error); a terrain that loads must
// answer every query with finite numbers and a unit normal. Anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics/terrain.hpp"

namespace {

namespace dyn = dyson::dynamics;

void query(const dyn::Terrain& terrain, const Eigen::Vector2d& xy) {
  const double height = terrain.height(xy.x(), xy.y());
  const Eigen::Vector3d normal = terrain.normal(xy.x(), xy.y());
  const double slope = terrain.slope_along(xy.x(), xy.y(), {1.0, 0.5});
  const dyn::SurfaceContact contact = terrain.contact({xy.x(), xy.y(), 0.05});
  const bool finite = std::isfinite(height) && normal.allFinite() && std::isfinite(slope) &&
                      std::isfinite(contact.depth) && contact.normal.allFinite() &&
                      contact.surface_point.allFinite();
  if (!finite || std::abs(normal.norm() - 1.0) > 1e-9) {
    std::fprintf(stderr, "terrain_fuzz: a terrain that loads answers (%g, %g) with height %g\n",
                 xy.x(), xy.y(), height);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const dyn::Terrain terrain = dyn::load_terrain(text, "input.json");
    std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero(), {2.5, 0.1}, {-1.0, 3.0}};
    for (const dyn::Terrain::Piece& piece : terrain.pieces()) {
      for (const Eigen::Vector2d& vertex : piece.polygon) points.push_back(vertex);
      points.push_back(0.5 * (piece.polygon[0] + piece.polygon[2]));
    }
    for (const Eigen::Vector2d& xy : points) {
      if (!xy.allFinite()) {
        std::fprintf(stderr, "terrain_fuzz: a terrain that loads has a non-finite vertex\n");
        std::abort();
      }
      query(terrain, xy);
    }
  } catch (const dyn::TerrainError&) {
  }
  return 0;
}
