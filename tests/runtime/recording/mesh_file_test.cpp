// URDF mesh references resolve as ROS tools resolve them, and are embedded as base64.
#include "runtime/recording/mesh_file.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/runtime/scratch_directory.hpp"

namespace dyson::runtime::recording {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDirectory;

// Relative to the URDF's folder, absolute, file:// and package:// (the package found among the
// URDF's folder, its ancestors and their children).
TEST(MeshFile, ResolvesEveryKindOfReference) {
  ScratchDirectory dir;
  const fs::path ws = dir.path() / "ws";
  fs::create_directories(ws / "robot_description" / "urdf");
  fs::create_directories(ws / "robot_meshes" / "meshes");
  const std::string urdf = (ws / "robot_description" / "urdf" / "robot.urdf").string();
  EXPECT_EQ(resolve_mesh("leg.stl", urdf), ws / "robot_description" / "urdf" / "leg.stl");
  EXPECT_EQ(resolve_mesh("/abs/leg.stl", urdf), fs::path("/abs/leg.stl"));
  EXPECT_EQ(resolve_mesh("file:///abs/leg.stl", urdf), fs::path("/abs/leg.stl"));
  EXPECT_EQ(resolve_mesh("package://robot_description/meshes/a.obj", urdf),
            ws / "robot_description" / "meshes" / "a.obj");
  EXPECT_EQ(resolve_mesh("package://robot_meshes/meshes/a.obj", urdf),
            ws / "robot_meshes" / "meshes" / "a.obj");
  EXPECT_EQ(resolve_mesh("package://nowhere/a.obj", urdf), std::nullopt);
  EXPECT_EQ(resolve_mesh("package://", urdf), std::nullopt);
}

// A mesh is read with its format; a missing file or another format says why.
TEST(MeshFile, ReadsStlAndObjAndSaysWhyNot) {
  ScratchDirectory dir;
  const std::string urdf = dir.file("robot.urdf");
  std::ofstream(dir.file("cube.OBJ")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::string why;
  const auto mesh = read_mesh("cube.OBJ", urdf, why);
  ASSERT_TRUE(mesh.has_value()) << why;
  EXPECT_EQ(mesh->format, "obj");
  EXPECT_EQ(mesh->bytes, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_FALSE(read_mesh("missing.stl", urdf, why).has_value());
  EXPECT_NE(why.find("missing.stl"), std::string::npos) << why;
  std::ofstream(dir.file("part.dae")) << "<COLLADA/>";
  EXPECT_FALSE(read_mesh("part.dae", urdf, why).has_value());
  EXPECT_EQ(why, "only STL and OBJ meshes are drawn");
}

}  // namespace
}  // namespace dyson::runtime::recording
