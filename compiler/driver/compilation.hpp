// The compiler pipeline, as a script: load (parse the main file and its imports), lower (names
// and types), elaborate (flatten a system), schedule (evaluation order and loops), emit (C++).
// Each step reports user errors to diagnostics(); internal errors throw InternalError.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/graph/dot_writer.hpp"
#include "compiler/graph/source_diagram.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/ir/network.hpp"
#include "compiler/passes/lower.hpp"
#include "compiler/source.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dyson::compiler {

// Documented limit (docs/language.md, Limits): the DND of a program, its imports included, in all.
inline constexpr std::size_t kProgramSizeLimit = std::size_t{256} << 20;

struct CompileOptions {
  // Where `import "x.dnd"` looks after the importing file's folder: then $DYSON_PATH, then the
  // block library (lib/).
  std::vector<std::filesystem::path> library_path;
  std::string system;        // which system to build when a file has several; "" = the only one
  bool dump_passes = false;  // print the IR after each pass (for Dyson's developers)
};

// The default library path: $DYSON_PATH (colon-separated), then the installed block library.
std::vector<std::filesystem::path> default_library_path();

class Compilation {
 public:
  explicit Compilation(CompileOptions options);

  // Parses `main_file` and, transitively, everything it imports.
  bool load(const std::filesystem::path& main_file);
  // Resolves names and checks types in every loaded module.
  bool check();
  // Flattens and schedules the chosen system of the main file.
  std::optional<ir::Network> network();
  // Generated C++ for a network.
  std::string emit(const ir::Network& network) const;
  // The lowered network's block diagram in Graphviz DOT (`dyson graph --lowered`).
  std::string emit_graph(const ir::Network& network) const;
  // The block diagram as the source writes it (`dyson graph`), in DOT: of `module`, or, if it
  // is "", of the system network() builds (which must then build), or, for a main file without
  // a system (and no --system asked for), of every module of that file, side by side. nullopt
  // after an error.
  std::optional<std::string> source_graph(const std::string& module,
                                          const graph::SourceDiagramOptions& options,
                                          const graph::DotOptions& dot);

  Diagnostics& diagnostics() { return diagnostics_; }
  const ir::Program& program() const { return program_; }
  // The syntax trees of every loaded file (the main file's first).
  const std::vector<passes::ParsedFile>& files() const { return files_; }
  // Every file the compilation read: the DND files, and the plants' models and terrains.
  std::vector<std::filesystem::path> read_files() const;

 private:
  struct PendingImport {
    std::filesystem::path path;
    std::string display_name;
    SourceLocation imported_from;
  };
  // Reads and parses one file (once: a file loaded before is returned as it is) and appends
  // the files it imports to `imports`.
  const SourceFile* load_file(const std::filesystem::path& path, std::string display_name,
                              SourceLocation imported_from, std::vector<PendingImport>& imports);
  // The system of the main file that network() builds (--system, or the only one), or nullptr
  // after reporting why there is none.
  const ir::Module* chosen_system();
  std::optional<std::filesystem::path> resolve_import(const SourceFile& from,
                                                      const std::string& name) const;
  // For an unknown module: the name of a .dnd file beside `from` or on the library path that
  // defines it (the file `import` would find), or nullopt.
  std::optional<std::string> find_library_module(const std::string& module,
                                                 const SourceFile& from) const;

  CompileOptions options_;
  SourceManager sources_;
  Diagnostics diagnostics_;
  std::vector<passes::ParsedFile> files_;
  const SourceFile* main_ = nullptr;
  std::size_t loaded_bytes_ = 0;  // of all files read, against kProgramSizeLimit
  ir::Program program_;
  bool built_ = false;  // network() has built the chosen system
};

// The seam to the dynamics library: loads a URDF model for plant checks.
std::optional<passes::PlantModelInfo> load_plant_model(const std::filesystem::path& path,
                                                       std::string& error);
// Reads and checks a terrain JSON file; returns its text.
std::optional<std::string> load_terrain_text(const std::filesystem::path& path, std::string& error);

}  // namespace dyson::compiler
