// The recording's header (docs/recording.md, "The header"): what the viewer draws and plots,
// built once before the first frame from the plant's model and terrain and the recorded signals.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "runtime/network.hpp"

namespace dyson::dynamics {
struct Model;
class Terrain;
}  // namespace dyson::dynamics

namespace dyson::runtime::recording {

struct FrameLayout;

struct SceneInputs {
  std::string_view system;                 // the network's name
  const dynamics::Model* model = nullptr;  // null: a network without a plant
  const dynamics::Terrain* terrain = nullptr;
  std::string_view urdf_path;  // where the model's mesh files are looked up from
  std::span<const SignalInfo> signals;
  double record_rate = 60.0;
  bool training = false;
  bool with_contacts = true;  // list the model's contact points (not for a model only drawn)
};

// The header's JSON text. Mesh files are read here (mesh_file.hpp); one that cannot be read is
// replaced by the body's generated shapes, with a warning on `warnings` (one line each).
std::string scene_header(const SceneInputs& inputs, const FrameLayout& layout,
                         std::string& warnings);

}  // namespace dyson::runtime::recording
