#include "runtime/recording/scene.hpp"

#include <nlohmann/json.hpp>

#include "dynamics/joint.hpp"
#include "dynamics/model.hpp"
#include "dynamics/terrain.hpp"
#include "runtime/recording/base64.hpp"
#include "runtime/recording/format.hpp"
#include "runtime/recording/generated_shapes.hpp"
#include "runtime/recording/mesh_file.hpp"

namespace dyson::runtime::recording {
namespace {

using nlohmann::json;

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

json geometry_json(const dynamics::VisualGeometry& g) {
  using Type = dynamics::VisualGeometry::Type;
  switch (g.type) {
    case Type::box: return {{"type", "box"}, {"size", vector_json(g.size)}};
    case Type::cylinder: return {{"type", "cylinder"}, {"radius", g.radius}, {"length", g.length}};
    case Type::sphere: return {{"type", "sphere"}, {"radius", g.radius}};
    case Type::capsule: return {{"type", "capsule"}, {"radius", g.radius}, {"length", g.length}};
    case Type::mesh: break;
  }
  return {{"type", "mesh"}, {"scale", vector_json(g.scale)}};
}

json visual_json(const dynamics::Visual& visual, json geometry, bool generated) {
  const Eigen::Quaterniond& r = visual.rotation;
  return {
      {"body", visual.body},
      {"link", visual.link},
      {"origin", {{"xyz", vector_json(visual.position)}, {"quat", {r.x(), r.y(), r.z(), r.w()}}}},
      {"geometry", std::move(geometry)},
      {"color", vector_json(visual.color)},
      {"generated", generated}};
}

json visuals_json(const SceneInputs& in, std::string& warnings) {
  const dynamics::Model& model = *in.model;
  json visuals = json::array();
  std::vector<bool> drawn(model.bodies.size(), false);
  for (const dynamics::Visual& visual : model.visuals) {
    json geometry = geometry_json(visual.geometry);
    if (visual.geometry.type == dynamics::VisualGeometry::Type::mesh) {
      std::string why;
      const std::optional<MeshFile> mesh =
          read_mesh(visual.geometry.mesh_filename, in.urdf_path, why);
      if (!mesh) {
        warnings += "warning: link '" + visual.link + "': mesh '" + visual.geometry.mesh_filename +
                    "' is not drawn: " + why + "\n";
        continue;
      }
      geometry["format"] = mesh->format;
      geometry["data"] = base64_encode(mesh->bytes);
    }
    if (visual.body >= 0) drawn[visual.body] = true;
    visuals.push_back(visual_json(visual, std::move(geometry), false));
  }
  for (int body = 0; body < model.num_bodies(); ++body) {
    if (drawn[body]) continue;
    for (const dynamics::Visual& shape : generated_shapes(model, body)) {
      visuals.push_back(visual_json(shape, geometry_json(shape.geometry), true));
    }
  }
  return visuals;
}

json bodies_json(const dynamics::Model& model) {
  json bodies = json::array();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const dynamics::Body& body = model.bodies[i];
    bodies.push_back({{"name", body.name},
                      {"parent", body.parent},
                      {"joint", model.joint_names[i]},
                      {"joint_type", dynamics::to_string(body.joint.type)}});
  }
  return bodies;
}

json joints_json(const dynamics::Model& model) {
  json joints = json::array();
  for (int i = 0; i < model.num_bodies(); ++i) {
    joints.push_back({{"name", model.joint_names[i]},
                      {"body", i},
                      {"type", dynamics::to_string(model.bodies[i].joint.type)},
                      {"q_index", model.joint_q_index[i]},
                      {"nq", dynamics::joint_nq(model.bodies[i].joint.type)}});
  }
  return joints;
}

json terrain_json(const dynamics::Terrain* terrain) {
  json pieces = json::array();
  if (terrain != nullptr) {
    for (const dynamics::Terrain::Piece& piece : terrain->pieces()) {
      json polygon = json::array();
      for (const Eigen::Vector2d& p : piece.polygon) polygon.push_back({p.x(), p.y()});
      pieces.push_back({{"name", piece.name},
                        {"polygon", std::move(polygon)},
                        {"height_at_origin", piece.height_at_origin},
                        {"gradient", {piece.gradient.x(), piece.gradient.y()}}});
    }
  }
  return {{"pieces", std::move(pieces)}};
}

}  // namespace

std::string scene_header(const SceneInputs& in, const FrameLayout& layout, std::string& warnings) {
  json header = {{"format", "dyson-recording"}, {"version", kVersion},
                 {"system", in.system},         {"record_rate", in.record_rate},
                 {"training", in.training},     {"frame_bytes", layout.frame_bytes()},
                 {"nq", layout.positions},      {"bodies", json::array()},
                 {"joints", json::array()},     {"visuals", json::array()},
                 {"contacts", json::array()},   {"terrain", terrain_json(in.terrain)},
                 {"signals", json::array()}};
  if (in.model != nullptr) {
    header["bodies"] = bodies_json(*in.model);
    header["joints"] = joints_json(*in.model);
    header["visuals"] = visuals_json(in, warnings);
    for (const dynamics::ContactPoint& c :
         in.with_contacts ? in.model->contact_points : std::vector<dynamics::ContactPoint>{}) {
      header["contacts"].push_back(
          {{"name", c.name}, {"body", c.body}, {"point", vector_json(c.point)}});
    }
  }
  for (const SignalInfo& s : in.signals) {
    header["signals"].push_back({{"name", s.name},
                                 {"type", s.type == SignalType::real ? "real" : "bool"},
                                 {"location", s.location}});
  }
  // Names from files (URDF, DND) are escaped by the JSON writer; invalid UTF-8 is replaced, never
  // passed through to the page.
  return header.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace dyson::runtime::recording
