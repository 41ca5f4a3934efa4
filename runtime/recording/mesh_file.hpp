// A URDF mesh reference (`<mesh filename=...>`) resolved to a file and read for embedding in a
// recording, so that a recording opens anywhere without the model's folder. File names are data:
// they are only ever opened as paths, never interpreted otherwise.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace dyson::runtime::recording {

// The largest mesh embedded (a recording must stay small enough to mail).
inline constexpr std::size_t kMaxMeshBytes = std::size_t{32} << 20;

struct MeshFile {
  std::string format;  // "stl" or "obj"
  std::string bytes;
};

// Where `filename` refers to, for a URDF read from `urdf_path`: a path relative to the URDF's
// folder, an absolute path, `file://PATH`, or `package://PKG/REST` (REST inside the nearest
// folder named PKG among the URDF's folder and its ancestors, as a ROS workspace lays them out).
std::optional<std::filesystem::path> resolve_mesh(std::string_view filename,
                                                  std::string_view urdf_path);

// Reads the mesh, or says why it cannot be used (not found, unreadable, too large, neither .stl
// nor .obj) in `why`.
std::optional<MeshFile> read_mesh(std::string_view filename, std::string_view urdf_path,
                                  std::string& why);

}  // namespace dyson::runtime::recording
