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
  std::vector<Joint> joints;                // every movable joint, in model order
  std::vector<std::string> links;           // the model's bodies (fixed joints merged)
  std::vector<std::string> contact_points;  // the URDF extension's <dyson:contact> names
  std::vector<std::string> probes;          // its <dyson:probe> names
};
// Loads a model file; on failure returns nullopt and sets `error`.
using PlantModelLoader =
    std::function<std::optional<PlantModelInfo>(const std::filesystem::path&, std::string& error)>;
// Reads and checks a terrain file (dynamics/terrain.hpp's JSON); returns its text, or nullopt
// and sets `error`.
using TerrainLoader =
    std::function<std::optional<std::string>(const std::filesystem::path&, std::string& error)>;
struct PlantLoaders {
  PlantModelLoader model;
  TerrainLoader terrain;
};
// For an unknown module: the file that `from` could import to have it (`lljc.dnd` for LLJC),
// found on the import path, or nullopt. Called only on the error path.
using LibraryModuleFinder =
    std::function<std::optional<std::string>(const std::string& module, const SourceFile& from)>;

// Lowers all files of one program (the main file and everything it imports, in any order).
// Precondition: every file parsed. Errors go to `diagnostics`; the result is complete only when
// none were reported.
// `find_module`, if set, names the file to import for an unknown module.
ir::Program lower(const std::vector<ParsedFile>& files, const PlantLoaders& loaders,
                  Diagnostics& diagnostics, const LibraryModuleFinder& find_module = {});

}  // namespace dyson::compiler::passes
