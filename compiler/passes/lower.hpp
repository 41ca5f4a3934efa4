// Pass 1: AST -> IR. Resolves every name, checks every type and every module's wiring (arity,
// drivers), loads and checks the plant's model, and reports what is wrong with file:line:col.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/parser/ast.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dyson::compiler::passes {

struct ParsedFile {
  const SourceFile* source;
  ast::File syntax;
};

// What lowering needs to know of a robot model: the seam to the dynamics library.
struct PlantModelInfo {
  std::string text;
  int num_positions = 0;
  int num_velocities = 0;
  struct Joint {
    std::string name;
    ir::JointKind kind;
    int q_index;
    int v_index;
  };
  std::vector<Joint> joints;  // the 1-DOF joints, which DND reads and drives
  struct OtherJoint {
    std::string name;
    std::string type;  // "spherical", "floating"
  };
  std::vector<OtherJoint> multi_dof_joints;  // not readable from DND yet
};
// Loads a model file; on failure returns nullopt and sets `error`.
using PlantModelLoader =
    std::function<std::optional<PlantModelInfo>(const std::filesystem::path&, std::string& error)>;

// Lowers all files of one program (the main file and everything it imports, in any order).
// Precondition: every file parsed. Errors go to `diagnostics`; the result is complete only when
// none were reported.
ir::Program lower(const std::vector<ParsedFile>& files, const PlantModelLoader& load_model,
                  Diagnostics& diagnostics);

}  // namespace dyson::compiler::passes
