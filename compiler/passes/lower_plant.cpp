#include "compiler/passes/lower_plant.hpp"

#include "compiler/passes/lower_expression.hpp"
#include "runtime/simulation/name_suggestions.hpp"

#include <filesystem>

namespace dyson::compiler::passes {

namespace {

// Where a ball joint's velocity and effort coordinates point: its child frame's axes.
constexpr const char* kAxes[] = {"x", "y", "z"};

const char* kind_name(ir::JointKind kind) {
  switch (kind) {
    case ir::JointKind::revolute: return "revolute";
    case ir::JointKind::prismatic: return "prismatic";
    case ir::JointKind::spherical: return "spherical";
    case ir::JointKind::floating: return "a floating base";
  }
  return "?";
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out;
}

// The DND quantities a target of this kind offers, for messages.
std::vector<std::string> measured_quantities(runtime::plant::MeasuredOn on) {
  std::vector<std::string> names;
  for (const auto& m : runtime::plant::measurement_table()) {
    if (m.on == on) names.emplace_back(m.quantity);
  }
  return names;
}

}  // namespace

std::unique_ptr<PlantBinding> PlantBinding::load(const SourceFile& file, const ast::Plant& syntax,
                                                 const PlantLoaders& loaders,
                                                 Diagnostics& diagnostics) {
  const auto at = [&](const x3::position_tagged& node) { return located(file, node); };
  if (syntax.loader.name != "urdf") {
    diagnostics.error(at(syntax.loader), "unknown model format '" + syntax.loader.name +
                                             "'; write urdf(\"file.urdf\")");
    return nullptr;
  }
  const auto directory = std::filesystem::path(file.path()).parent_path();
  const auto display_directory = std::filesystem::path(file.display_name()).parent_path();
  std::string error;
  auto info = loaders.model(directory / syntax.path.text, error);
  if (!info) {
    diagnostics.error(at(syntax.path), "cannot load the plant model: " + error);
    return nullptr;
  }
  auto plant = std::make_unique<ir::Plant>();
  plant->name = syntax.name.name;
  plant->model_display_path = (display_directory / syntax.path.text).lexically_normal().string();
  plant->model_text = std::move(info->text);
  plant->num_positions = info->num_positions;
  plant->num_velocities = info->num_velocities;
  plant->location = at(syntax.name);
  for (const auto& j : info->joints) {
    ir::Plant::Joint joint{j.name, j.kind, j.q_index, j.v_index, {}};
    joint.initial.resize(ir::initial_settings(j.kind).size());
    plant->joints.push_back(std::move(joint));
  }
  bool terrain_given = false;
  for (const auto& option : syntax.options) {
    if (option.name.name != "terrain") {
      diagnostics.error(at(option.name), "unknown plant option '" + option.name.name +
                                             "'; the option is terrain = \"file.json\"");
      return nullptr;
    }
    if (terrain_given) {
      diagnostics.error(at(option.name), "the terrain is given twice");
      return nullptr;
    }
    terrain_given = true;
    auto text = loaders.terrain(directory / option.value.text, error);
    if (!text) {
      diagnostics.error(at(option.value), "cannot load the terrain: " + error);
      return nullptr;
    }
    plant->terrain_display_path =
        (display_directory / option.value.text).lexically_normal().string();
    plant->terrain_text = std::move(*text);
  }
  return std::unique_ptr<PlantBinding>(
      new PlantBinding(file, std::move(*info), std::move(plant), diagnostics));
}

PlantBinding::PlantBinding(const SourceFile& file, PlantModelInfo info,
                           std::unique_ptr<ir::Plant> plant, Diagnostics& diagnostics)
    : file_(file),
      info_(std::move(info)),
      owned_(std::move(plant)),
      plant_(owned_.get()),
      diagnostics_(diagnostics) {}

SourceLocation PlantBinding::at(const x3::position_tagged& node) const {
  return located(file_, node);
}

int PlantBinding::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < plant_->joints.size(); ++i) {
    if (plant_->joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool PlantBinding::is_link(std::string_view name) const {
  for (const auto& l : info_.links) {
    if (l == name) return true;
  }
  return false;
}

bool PlantBinding::is_contact_point(std::string_view name) const {
  for (const auto& c : info_.contact_points) {
    if (c == name) return true;
  }
  return false;
}

bool PlantBinding::is_probe(std::string_view name) const {
  for (const auto& p : info_.probes) {
    if (p == name) return true;
  }
  return false;
}

void PlantBinding::unknown(const ast::Identifier& name) {
  std::vector<std::string_view> names;
  for (const auto& j : plant_->joints) names.push_back(j.name);
  for (const auto& l : info_.links) names.push_back(l);
  for (const auto& c : info_.contact_points) names.push_back(c);
  for (const auto& p : info_.probes) names.push_back(p);
  diagnostics_.error(at(name), "the plant model '" + plant_->model_display_path +
                                   "' has no joint, link, contact point or probe '" + name.name +
                                   "'" + runtime::simulation::did_you_mean(name.name, names));
}

ir::ExprPtr PlantBinding::measured(const std::string& target,
                                   const runtime::plant::MeasurementInfo& info,
                                   SourceLocation where) {
  auto& list = plant_->measurements;
  std::size_t k = 0;
  while (k < list.size() && (list[k].target != target || list[k].quantity != info.quantity)) ++k;
  const ir::Type type = info.boolean ? ir::Type::boolean : ir::Type::real;
  if (k == list.size()) list.push_back({target, info.quantity, type});
  return ir::reference(
      {ir::RefKind::sensor, static_cast<int>(k), static_cast<int>(ir::SensorQuantity::measured)},
      type, where);
}

ir::ExprPtr PlantBinding::read(const ast::Path& path, SourceLocation where) {
  const std::string& head = path.parts[0].name;
  const ast::Identifier& name = path.parts[1];
  const std::string quantity = path.parts.size() == 3 ? path.parts[2].name : "";
  const int j = find_joint(name.name);
  const bool link = is_link(name.name);
  const bool point = is_contact_point(name.name);
  const bool probe = is_probe(name.name);
  if (j < 0 && !link && !point && !probe) {
    unknown(name);
    return nullptr;
  }
  std::vector<std::string> offered;  // what this name can be read as, for the message
  if (j >= 0) {
    const auto& joint = plant_->joints[static_cast<std::size_t>(j)];
    using Q = ir::SensorQuantity;
    const auto sensor = [&](Q q, int index) {
      return ir::reference({ir::RefKind::sensor, index, static_cast<int>(q)}, ir::Type::real,
                           where);
    };
    if (joint.kind == ir::JointKind::revolute || joint.kind == ir::JointKind::prismatic) {
      if (quantity == "pos") return sensor(Q::position, joint.q_index);
      if (quantity == "vel") return sensor(Q::velocity, joint.v_index);
      offered = {"pos", "vel"};
    } else if (joint.kind == ir::JointKind::spherical) {
      for (int axis = 0; axis < 3; ++axis) {
        if (quantity == std::string("rate_") + kAxes[axis]) {
          return sensor(Q::velocity, joint.v_index + axis);
        }
        offered.push_back(std::string("rate_") + kAxes[axis]);
      }
      if (const auto* m = find_measurement(runtime::plant::MeasuredOn::spherical_joint, quantity)) {
        return measured(name.name, *m, where);
      }
      for (auto& q : measured_quantities(runtime::plant::MeasuredOn::spherical_joint)) {
        offered.push_back(q);
      }
    }
  }
  if (link) {
    if (const auto* m = find_measurement(runtime::plant::MeasuredOn::link, quantity)) {
      return measured(name.name, *m, where);
    }
    for (auto& q : measured_quantities(runtime::plant::MeasuredOn::link)) offered.push_back(q);
  }
  if (point) {
    if (const auto* m = find_measurement(runtime::plant::MeasuredOn::contact_point, quantity)) {
      return measured(name.name, *m, where);
    }
    for (auto& q : measured_quantities(runtime::plant::MeasuredOn::contact_point))
      offered.push_back(q);
  }
  if (probe) {
    if (const auto* m = find_measurement(runtime::plant::MeasuredOn::probe, quantity)) {
      return measured(name.name, *m, where);
    }
    for (auto& q : measured_quantities(runtime::plant::MeasuredOn::probe)) offered.push_back(q);
  }
  const std::string what = head + "." + name.name;
  if (quantity.empty()) {
    diagnostics_.error(
        where, "'" + what + "' is part of the plant; read one of its sensors: " + joined(offered));
    return nullptr;
  }
  std::vector<std::string_view> candidates(offered.begin(), offered.end());
  diagnostics_.error(at(path.parts[2]),
                     "'" + what + "' has no sensor '" + quantity + "'" +
                         runtime::simulation::did_you_mean(quantity, candidates) +
                         " (its sensors: " + joined(offered) + ")");
  return nullptr;
}

std::optional<PlantBinding::ActuatorTarget> PlantBinding::actuator(const ast::Path& path) {
  const std::string& head = path.parts[0].name;
  const std::string& name = path.parts[1].name;
  const std::string& quantity = path.parts[2].name;
  const int j = find_joint(name);
  if (j < 0) {
    if (is_link(name) || is_contact_point(name) || is_probe(name)) {
      diagnostics_.error(at(path), "'" + head + "." + name + "." + quantity +
                                       "' cannot be driven: only joints have actuators");
    } else {
      unknown(path.parts[1]);
    }
    return std::nullopt;
  }
  const auto& joint = plant_->joints[static_cast<std::size_t>(j)];
  std::string expected;
  switch (joint.kind) {
    case ir::JointKind::revolute:
    case ir::JointKind::prismatic: {
      // A revolute joint takes a torque, a prismatic one a force: the name says which it is.
      const std::string actuator = joint.kind == ir::JointKind::prismatic ? "force" : "torque";
      if (quantity == actuator) return ActuatorTarget{joint.v_index, name + "." + actuator};
      expected = "'" + head + "." + name + "." + actuator + "'";
      break;
    }
    case ir::JointKind::spherical:
      for (int axis = 0; axis < 3; ++axis) {
        const std::string actuator = std::string("torque_") + kAxes[axis];
        if (quantity == actuator) {
          return ActuatorTarget{joint.v_index + axis, name + "." + actuator};
        }
      }
      expected = "'" + head + "." + name + ".torque_x', '.torque_y' and '.torque_z' (child frame)";
      break;
    case ir::JointKind::floating:
      diagnostics_.error(at(path), "'" + head + "." + name + "." + quantity +
                                       "' cannot be driven: joint '" + name +
                                       "' is a floating base, which has no actuator");
      return std::nullopt;
  }
  diagnostics_.error(at(path.parts[2]),
                     "'" + head + "." + name + "." + quantity + "' cannot be driven: joint '" +
                         name + "' is " + kind_name(joint.kind) + ", its actuator" +
                         (joint.kind == ir::JointKind::spherical ? "s are " : " is ") + expected);
  return std::nullopt;
}

std::optional<PlantBinding::SettingTarget> PlantBinding::setting(const ast::Path& path) {
  const auto error = [&](const std::string& message) {
    diagnostics_.error(at(path), message);
    return std::nullopt;
  };
  if (path.parts.size() != 2) {
    return error("a plant setting is 'joint.setting = value;', e.g. 'hinge.q0 = 0.3;'");
  }
  const int j = find_joint(path.parts[0].name);
  if (j < 0) {
    unknown(path.parts[0]);
    return std::nullopt;
  }
  const auto& joint = plant_->joints[static_cast<std::size_t>(j)];
  const auto settings = ir::initial_settings(joint.kind);
  std::vector<std::string> names;
  for (std::size_t k = 0; k < settings.size(); ++k) {
    if (path.parts[1].name == settings[k]) return SettingTarget{j, static_cast<int>(k)};
    names.emplace_back(settings[k]);
  }
  if (names.empty()) {
    return error("joint '" + joint.name + "' is " + kind_name(joint.kind) +
                 ": it starts at rest in its neutral position and has no settings");
  }
  return error("joint '" + joint.name + "' is " + kind_name(joint.kind) + "; its settings are " +
               joined(names) +
               (joint.kind == ir::JointKind::floating ? "" : " (initial position and velocity)"));
}

}  // namespace dyson::compiler::passes
