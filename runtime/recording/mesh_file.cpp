#include "runtime/recording/mesh_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <system_error>

namespace dyson::runtime::recording {

namespace fs = std::filesystem;

std::optional<fs::path> resolve_mesh(std::string_view filename, std::string_view urdf_path) {
  const fs::path base = fs::path(urdf_path).parent_path();
  constexpr std::string_view file_scheme = "file://";
  constexpr std::string_view package_scheme = "package://";
  if (filename.starts_with(file_scheme)) return fs::path(filename.substr(file_scheme.size()));
  if (filename.starts_with(package_scheme)) {
    const std::string_view rest = filename.substr(package_scheme.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string_view::npos || slash == 0) return std::nullopt;
    const fs::path package(rest.substr(0, slash));
    const fs::path inside(rest.substr(slash + 1));
    std::error_code error;
    // The URDF's own folder may be the package itself (package://robot/meshes/... from
    // robot/urdf/robot.urdf): look for PKG among the folder and its ancestors, and beside them.
    const fs::path start = fs::absolute(base, error);
    if (error) return std::nullopt;
    for (fs::path folder = start; !folder.empty(); folder = folder.parent_path()) {
      if (folder.filename() == package) return folder / inside;
      std::error_code missing;  // a folder that is not there is no error: look further up
      if (fs::is_directory(folder / package, missing)) return folder / package / inside;
      if (folder == folder.parent_path()) break;
    }
    return std::nullopt;
  }
  const fs::path path(filename);
  return path.is_absolute() ? path : base / path;
}

std::optional<MeshFile> read_mesh(std::string_view filename, std::string_view urdf_path,
                                  std::string& why) {
  const std::optional<fs::path> path = resolve_mesh(filename, urdf_path);
  if (!path) {
    why = "cannot resolve it (package not found beside the URDF)";
    return std::nullopt;
  }
  std::string extension = path->extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl" && extension != ".obj") {
    why = "only STL and OBJ meshes are drawn";
    return std::nullopt;
  }
  std::error_code error;
  const auto size = fs::file_size(*path, error);
  if (error) {
    why = "cannot read '" + path->string() + "': " + error.message();
    return std::nullopt;
  }
  if (size > kMaxMeshBytes) {
    why = "'" + path->string() + "' is larger than 32 MiB";
    return std::nullopt;
  }
  std::ifstream in(*path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) {
    why = "cannot read '" + path->string() + "'";
    return std::nullopt;
  }
  return MeshFile{extension.substr(1), std::move(bytes).str()};
}

}  // namespace dyson::runtime::recording
