// The recording's header as the viewer reads it: meshes embedded from the URDF's folder, a mesh
// that cannot be read replaced by generated shapes with a warning, names from the URDF kept as
// data, and the biped's recording within the size the format promises.
#include "runtime/recording/scene.hpp"

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dynamics/terrain.hpp"
#include "dynamics/urdf_loader.hpp"
#include "runtime/recording/base64.hpp"
#include "runtime/recording/format.hpp"
#include "tests/runtime/scratch_directory.hpp"

namespace dyson::runtime::recording {
namespace {

using testing::ScratchDirectory;

std::string arm_urdf(const std::string& mesh, const std::string& joint_name) {
  return "<robot name='r'><link name='base'/><link name='arm'><inertial><mass value='1'/>"
         "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>"
         "<visual><geometry><mesh filename='" +
         mesh + "'/></geometry></visual></link><joint name='" + joint_name +
         "' type='continuous'><parent link='base'/><child link='arm'/><axis xyz='0 1 0'/>"
         "</joint></robot>";
}

nlohmann::json header(const dynamics::Model& model, const std::string& urdf_path,
                      std::string& warnings) {
  SceneInputs in;
  in.system = "S";
  in.model = &model;
  in.urdf_path = urdf_path;
  FrameLayout layout;
  layout.bodies = 1;
  layout.positions = 1;
  return nlohmann::json::parse(scene_header(in, layout, warnings));
}

// An OBJ beside the URDF is embedded byte for byte, in base64.
TEST(Scene, EmbedsMeshFiles) {
  ScratchDirectory dir;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir.file("arm.obj")) << obj;
  const dynamics::Model model = dynamics::load_urdf(arm_urdf("arm.obj", "j"), "arm.urdf");
  std::string warnings;
  const nlohmann::json h = header(model, dir.file("arm.urdf"), warnings);
  EXPECT_EQ(warnings, "");
  ASSERT_EQ(h.at("visuals").size(), 1u);
  const auto& geometry = h.at("visuals")[0].at("geometry");
  EXPECT_EQ(geometry.at("type"), "mesh");
  EXPECT_EQ(geometry.at("format"), "obj");
  EXPECT_EQ(base64_decode(geometry.at("data").get<std::string>()), obj);
}

// A missing mesh is a warning naming the link and the file, and the body is still drawn.
TEST(Scene, MissingMeshFallsBackToGeneratedShapes) {
  ScratchDirectory dir;
  const dynamics::Model model = dynamics::load_urdf(arm_urdf("gone.stl", "j"), "arm.urdf");
  std::string warnings;
  const nlohmann::json h = header(model, dir.file("arm.urdf"), warnings);
  EXPECT_NE(warnings.find("warning: link 'arm': mesh 'gone.stl' is not drawn"), std::string::npos)
      << warnings;
  ASSERT_FALSE(h.at("visuals").empty());
  for (const auto& visual : h.at("visuals")) EXPECT_TRUE(visual.at("generated").get<bool>());
}

// Quotes, angle brackets and script in a joint's name stay a string in the JSON.
TEST(Scene, NamesFromTheUrdfAreData) {
  ScratchDirectory dir;
  const std::string name = "a\"</script><script>alert(1)</script>";
  const dynamics::Model model = dynamics::load_urdf(
      arm_urdf("gone.stl", "a&quot;&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;"),
      "arm.urdf");
  std::string warnings;
  const nlohmann::json h = header(model, dir.file("arm.urdf"), warnings);
  EXPECT_EQ(h.at("joints")[0].at("name"), name);
}

// 300 s of the biped at 60 Hz with 40 signals: well under the 50 MB the issue allows.
TEST(Scene, BipedRecordingIsCompact) {
  const dynamics::Model model =
      dynamics::load_urdf_file(DYSON_SOURCE_DIR "/examples/biped/biped.urdf");
  FrameLayout layout;
  layout.bodies = static_cast<std::size_t>(model.num_bodies());
  layout.contacts = model.contact_points.size();
  layout.positions = static_cast<std::size_t>(model.nq);
  layout.signals = 40;
  const double bytes = 18'000.0 * static_cast<double>(kRecordHeadBytes + layout.frame_bytes());
  EXPECT_LT(bytes, 25e6) << layout.frame_bytes() << " bytes a frame";
}

}  // namespace
}  // namespace dyson::runtime::recording
