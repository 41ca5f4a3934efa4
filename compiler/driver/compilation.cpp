#include "compiler/driver/compilation.hpp"

#include "compiler/codegen/cpp_emitter.hpp"
#include "compiler/codegen/dot_emitter.hpp"
#include "compiler/driver/toolchain_layout.hpp"
#include "compiler/parser/grammar.hpp"
#include "compiler/passes/elaborate.hpp"
#include "compiler/passes/events.hpp"
#include "compiler/passes/schedule.hpp"
#include "compiler/version.hpp"
#include "dynamics/terrain.hpp"
#include "dynamics/urdf_loader.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

namespace dyson::compiler {

namespace fs = std::filesystem;

namespace {
// A path as a user would type it here: relative to the working directory when inside it.
std::string display_path(const fs::path& p) {
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(p, ec);
  const fs::path relative = (ec ? p : absolute).lexically_relative(fs::current_path(ec));
  const bool inside = !relative.empty() && *relative.begin() != "..";
  return inside ? relative.string() : (ec ? p : absolute).string();
}
}  // namespace

std::vector<fs::path> default_library_path() {
  std::vector<fs::path> path;
  if (const char* env = std::getenv("DYSON_PATH")) {
    std::stringstream list(env);
    std::string item;
    while (std::getline(list, item, ':')) {
      if (!item.empty()) path.emplace_back(item);
    }
  }
  path.push_back(toolchain_layout().block_library);
  return path;
}

Compilation::Compilation(CompileOptions options) : options_(std::move(options)) {}

const SourceFile* Compilation::load_file(const fs::path& path, std::string display_name,
                                         SourceLocation imported_from,
                                         std::vector<PendingImport>& imports) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  if (const SourceFile* existing = sources_.find(ec ? path : canonical)) return existing;
  // Refused before it is read, so that a huge file cannot exhaust memory (parse() checks too).
  if (const auto size = fs::file_size(path, ec); !ec && size > parser::kSourceSizeLimit) {
    diagnostics_.error(imported_from, "'" + path.string() + "' is " + std::to_string(size >> 20) +
                                          " MiB; DND files are limited to " +
                                          std::to_string(parser::kSourceSizeLimit >> 20) +
                                          " MiB (docs/language.md, Limits)");
    return nullptr;
  } else if (!ec && loaded_bytes_ + size > kProgramSizeLimit) {
    diagnostics_.error(imported_from, "importing '" + path.string() + "' takes the program past " +
                                          std::to_string(kProgramSizeLimit >> 20) +
                                          " MiB of DND in all (docs/language.md, Limits)");
    return nullptr;
  }
  const SourceFile* file = sources_.load(path, std::move(display_name));
  if (!file) {
    diagnostics_.error(imported_from, "cannot read '" + path.string() + "'");
    return nullptr;
  }
  loaded_bytes_ += file->text().size();
  auto parsed = parser::parse(file->text());
  if (!parsed.file) {
    diagnostics_.error(file->location(parsed.error_offset), parsed.error_message);
    if (!parsed.hint.empty()) diagnostics_.note(file->location(parsed.hint_offset), parsed.hint);
    return file;
  }
  files_.push_back({file, std::move(*parsed.file)});
  for (const auto& item : files_.back().syntax.items) {
    const auto* imp = boost::get<ast::Import>(&item);
    if (!imp) continue;
    const SourceLocation where = file->location(static_cast<std::size_t>(imp->path.id_first));
    auto resolved = resolve_import(*file, imp->path.text);
    if (!resolved) {
      std::string places = display_path(file->path().parent_path());
      for (const auto& dir : options_.library_path) places += ", " + display_path(dir);
      diagnostics_.error(where, "cannot find '" + imp->path.text + "' (looked in " + places + ")");
      continue;
    }
    // Shown relative to the working directory where possible, as compilers do.
    imports.push_back({*resolved, display_path(*resolved), where});
  }
  return file;
}

std::optional<fs::path> Compilation::resolve_import(const SourceFile& from,
                                                    const std::string& name) const {
  std::vector<fs::path> places{from.path().parent_path()};
  places.insert(places.end(), options_.library_path.begin(), options_.library_path.end());
  for (const auto& dir : places) {
    const fs::path candidate = dir / name;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return fs::weakly_canonical(candidate, ec);
  }
  return std::nullopt;
}

std::optional<std::string> Compilation::find_library_module(const std::string& module,
                                                            const SourceFile& from) const {
  // Only on the error path, and bounded: a folder's first files, of a library file's size, and
  // 16 MiB of DND in all.
  constexpr std::size_t kFilesPerFolder = 256;
  constexpr std::uintmax_t kFileSize = std::uintmax_t{1} << 20;
  std::uintmax_t budget = std::uintmax_t{16} << 20;
  std::vector<fs::path> places{from.path().parent_path()};
  places.insert(places.end(), options_.library_path.begin(), options_.library_path.end());
  for (const auto& dir : places) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (fs::directory_iterator it(dir, ec), end;
         !ec && it != end && files.size() < kFilesPerFolder; it.increment(ec)) {
      std::error_code entry_ec;  // an entry that cannot be examined is skipped, not the folder
      if (it->path().extension() == ".dnd" && it->is_regular_file(entry_ec)) {
        files.push_back(it->path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& path : files) {
      if (sources_.find(fs::weakly_canonical(path, ec))) continue;  // loaded: not where it is
      const auto size = fs::file_size(path, ec);
      if (ec || size > kFileSize) continue;
      if (size > budget) return std::nullopt;
      budget -= size;
      std::ifstream in(path, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      const auto parsed = parser::parse(text);
      if (!parsed.file) continue;
      for (const auto& item : parsed.file->items) {
        const auto* m = boost::get<ast::Module>(&item);
        if (m && m->name.name == module) return path.filename().string();
      }
    }
  }
  return std::nullopt;
}

bool Compilation::load(const fs::path& main_file) {
  // Each file, then its imports in the order written, depth first, so that files_ holds every
  // file once, the main file first; with a stack, not recursion, so that a chain of files that
  // each import the next may be of any length.
  std::vector<PendingImport> stack{{main_file, main_file.string(), SourceLocation{}}};
  std::vector<PendingImport> imports;
  bool is_main = true;
  while (!stack.empty()) {
    PendingImport next = std::move(stack.back());
    stack.pop_back();
    imports.clear();
    const SourceFile* file =
        load_file(next.path, std::move(next.display_name), next.imported_from, imports);
    if (is_main) main_ = file;
    is_main = false;
    stack.insert(stack.end(), std::make_move_iterator(imports.rbegin()),
                 std::make_move_iterator(imports.rend()));
  }
  return main_ && !diagnostics_.has_errors();
}

bool Compilation::check() {
  if (diagnostics_.has_errors()) return false;
  program_ = passes::lower(files_, {load_plant_model, load_terrain_text}, diagnostics_,
                           [this](const std::string& module, const SourceFile& from) {
                             return find_library_module(module, from);
                           });
  return !diagnostics_.has_errors();
}

const ir::Module* Compilation::chosen_system() {
  std::vector<const ir::Module*> systems;
  for (const auto& m : program_.modules) {
    if (m->is_system && m->location.file == main_) systems.push_back(m.get());
  }
  if (!options_.system.empty()) {
    for (const auto* s : systems) {
      if (s->name == options_.system) return s;
    }
    diagnostics_.error(main_->location(0),
                       "no system named '" + options_.system + "' in " + main_->display_name());
    return nullptr;
  }
  if (systems.size() == 1) return systems.front();
  if (systems.empty()) {
    diagnostics_.error(main_->location(0),
                       "no system in " + main_->display_name() +
                           ": a simulator needs one 'system' (a file of modules can only be "
                           "checked)");
    return nullptr;
  }
  diagnostics_.error(systems[1]->location, "several systems in " + main_->display_name() +
                                               "; choose one with --system NAME");
  return nullptr;
}

std::vector<fs::path> Compilation::read_files() const {
  std::vector<fs::path> out;
  for (const auto& f : files_) out.push_back(f.source->path());
  for (const auto& m : program_.modules) {
    if (!m->plant) continue;
    for (const auto& p : {m->plant->model_display_path, m->plant->terrain_display_path}) {
      if (!p.empty()) out.emplace_back(p);
    }
  }
  return out;
}

std::optional<ir::Network> Compilation::network() {
  if (diagnostics_.has_errors()) return std::nullopt;
  const ir::Module* chosen = chosen_system();
  if (!chosen) return std::nullopt;
  ir::Network network = passes::elaborate(*chosen, diagnostics_);
  if (diagnostics_.has_errors()) return std::nullopt;
  if (!passes::schedule(network, diagnostics_)) return std::nullopt;
  passes::find_events(network);
  built_ = true;
  return network;
}

std::string Compilation::emit(const ir::Network& network) const {
  return codegen::emit_cpp(network, {kVersion});
}

std::string Compilation::emit_graph(const ir::Network& network) const {
  return codegen::emit_dot(network);
}

std::optional<std::string> Compilation::source_graph(const std::string& module,
                                                     const graph::SourceDiagramOptions& options,
                                                     const graph::DotOptions& dot) {
  if (diagnostics_.has_errors()) return std::nullopt;
  const ir::Module* root = nullptr;
  if (module.empty() && options_.system.empty()) {
    // A file of modules has no system to draw: its modules, each on its own, one beside the
    // other (what a reader of a block library wants to see), rather than an error about
    // simulators.
    std::vector<const ir::Module*> modules;
    bool has_system = false;
    for (const auto& m : program_.modules) {
      if (m->location.file != main_) continue;
      has_system |= m->is_system;
      modules.push_back(m.get());
    }
    if (!has_system) {
      if (modules.empty()) {
        diagnostics_.error(main_->location(0), "nothing to draw: " + main_->display_name() +
                                                   " has no system and no module");
        return std::nullopt;
      }
      return graph::write_dot(
          graph::modules_diagram(files_, program_, modules, "modules of " + main_->display_name(),
                                 options),
          dot);
    }
  }
  if (module.empty()) {
    // The system as a simulator would build it, so that what cannot run is not drawn either.
    if (!built_ && !network()) return std::nullopt;
    root = chosen_system();
  } else {
    root = program_.find(module);
    if (!root) {
      diagnostics_.error(main_->location(0), "no module or system named '" + module + "' in " +
                                                 main_->display_name() + " or its imports");
      return std::nullopt;
    }
  }
  return graph::write_dot(graph::source_diagram(files_, program_, *root, options), dot);
}

namespace {
std::optional<std::string> read_file(const fs::path& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read '" + path.string() + "'";
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return std::move(text).str();
}

passes::PlantModelInfo::Joint joint_info(const dynamics::Model& model, std::size_t j) {
  using dynamics::JointType;
  ir::JointKind kind = ir::JointKind::revolute;
  switch (model.bodies[j].joint.type) {
    case JointType::revolute: kind = ir::JointKind::revolute; break;
    case JointType::prismatic: kind = ir::JointKind::prismatic; break;
    case JointType::spherical: kind = ir::JointKind::spherical; break;
    case JointType::floating: kind = ir::JointKind::floating; break;
  }
  return {model.joint_names[j], kind, model.joint_q_index[j], model.joint_v_index[j]};
}
}  // namespace

std::optional<passes::PlantModelInfo> load_plant_model(const fs::path& path, std::string& error) {
  auto text = read_file(path, error);
  if (!text) return std::nullopt;
  try {
    const dynamics::Model model = dynamics::load_urdf(*text, path.filename().string());
    passes::PlantModelInfo info;
    info.text = std::move(*text);
    info.num_positions = model.nq;
    info.num_velocities = model.nv;
    for (std::size_t j = 0; j < model.joint_names.size(); ++j) {
      info.joints.push_back(joint_info(model, j));
    }
    info.links = model.body_names;
    for (const auto& c : model.contact_points) info.contact_points.push_back(c.name);
    for (const auto& p : model.probes) info.probes.push_back(p.name);
    return info;
  } catch (const dynamics::ModelError& e) {
    error = e.what();
    return std::nullopt;
  }
}

std::optional<std::string> load_terrain_text(const fs::path& path, std::string& error) {
  auto text = read_file(path, error);
  if (!text) return std::nullopt;
  try {
    static_cast<void>(dynamics::load_terrain(*text, path.filename().string()));
    return text;
  } catch (const dynamics::TerrainError& e) {
    error = e.what();
    return std::nullopt;
  }
}

}  // namespace dyson::compiler
