// Internal to passes/lower: a system's plant. Loads and checks the robot model and the terrain
// (file errors located at the DND string), and resolves `plant.<name>.<quantity>`: joint
// sensors and actuators, and the measured sensors of links, contact points and ball joints
// (runtime/plant/plant_measurement.hpp), with file:line:col errors for names the model lacks.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/parser/ast.hpp"
#include "compiler/passes/lower.hpp"

#include <memory>
#include <optional>
#include <string>

#include "runtime/plant/plant_measurement.hpp"

namespace dyson::compiler::passes {

namespace x3 = boost::spirit::x3;

class PlantBinding {
 public:
  // Loads the model and terrain of `syntax`; returns null after reporting what failed. The
  // initial-state settings of the plant block are left to set_initial().
  static std::unique_ptr<PlantBinding> load(const SourceFile& file, const ast::Plant& syntax,
                                            const PlantLoaders& loaders, Diagnostics& diagnostics);

  // The plant's IR, moved into the module by the caller; the binding keeps a pointer to it.
  std::unique_ptr<ir::Plant> take_plant() { return std::move(owned_); }

  // `plant.name.quantity` read in an expression: a sensor reference, or null after reporting.
  ir::ExprPtr read(const ast::Path& path, SourceLocation where);

  // `plant.name.quantity = ...`: the velocity coordinate it drives, or nullopt after reporting.
  struct ActuatorTarget {
    int coordinate;
    std::string name;  // "hinge.torque"
  };
  std::optional<ActuatorTarget> actuator(const ast::Path& path);

  // `joint.setting = value` in the plant block: which joint, which initial_settings() slot.
  struct SettingTarget {
    int joint;
    int slot;
  };
  std::optional<SettingTarget> setting(const ast::Path& path);

  const ir::Plant& plant() const { return *plant_; }

 private:
  PlantBinding(const SourceFile& file, PlantModelInfo info, std::unique_ptr<ir::Plant> plant,
               Diagnostics& diagnostics);
  SourceLocation at(const x3::position_tagged& node) const;
  int find_joint(std::string_view name) const;
  bool is_link(std::string_view name) const;
  bool is_contact_point(std::string_view name) const;
  bool is_probe(std::string_view name) const;
  // Reports an unknown name with suggestions.
  void unknown(const ast::Identifier& name);
  ir::ExprPtr measured(const std::string& target, const runtime::plant::MeasurementInfo& info,
                       SourceLocation where);

  const SourceFile& file_;
  PlantModelInfo info_;
  std::unique_ptr<ir::Plant> owned_;
  ir::Plant* plant_;
  Diagnostics& diagnostics_;
};

}  // namespace dyson::compiler::passes
