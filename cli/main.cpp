// `dyson`: the command-line tool. check, emit, build, run, graph and sweep a DND file; dynamics,
// view, movie and diff (two traces).
#include "cli/diff_command.hpp"
#include "cli/dynamics_command.hpp"
#include "cli/jit_run.hpp"
#include "cli/sweep_command.hpp"
#include "cli/view_command.hpp"
#include "cli/watch_command.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/depfile.hpp"
#include "compiler/driver/process.hpp"
#include "compiler/driver/simulator_build.hpp"
#include "compiler/git_revision.hpp"
#include "compiler/version.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/run_options.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::Compilation;
using dyson::compiler::CompileOptions;

struct CommonOptions {
  std::string file;
  std::string system;
  std::vector<std::string> library_path;
};

void add_common(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("file", o.file, "the DND file")->required();
  cmd.add_option("--system", o.system, "the system to build, when the file has several");
  cmd.add_option("-I,--library-path", o.library_path,
                 "a folder to search for imports (before $DYSON_PATH and the block library)");
}

CompileOptions compile_options(const CommonOptions& o) {
  CompileOptions options;
  for (const auto& p : o.library_path) options.library_path.emplace_back(p);
  for (auto& p : dyson::compiler::default_library_path()) options.library_path.push_back(p);
  options.system = o.system;
  return options;
}

enum class Output { cpp, graph };

// A system elaborated into its flat network, with the compilation its plant lives in.
struct ElaboratedSystem {
  std::unique_ptr<Compilation> compilation;
  dyson::compiler::ir::Network network;
};

// Parses, checks and elaborates; prints diagnostics. Null after an error. With `read`, also the
// files it read (the main file whatever happened), for `run --watch`.
std::shared_ptr<const ElaboratedSystem> elaborate(const CommonOptions& o,
                                                  std::vector<fs::path>* read = nullptr,
                                                  bool report = true) {
  auto c = std::make_unique<Compilation>(compile_options(o));
  std::optional<dyson::compiler::ir::Network> network;
  if (c->load(o.file) && c->check()) network = c->network();
  if (read) {
    *read = c->read_files();
    read->emplace_back(o.file);
  }
  if (report) c->diagnostics().print(std::cerr);
  if (c->diagnostics().has_errors() || !network) return nullptr;
  return std::make_shared<const ElaboratedSystem>(
      ElaboratedSystem{std::move(c), std::move(*network)});
}

// Parses, checks, elaborates; prints diagnostics. Returns the generated C++ (or the DOT graph)
// of the system, or "" for a file without one when `need_system` is false (`dyson check` of a
// file of modules). With `read`, also the files it read, as elaborate() says.
std::optional<std::string> compile(const CommonOptions& o, bool need_system,
                                   Output kind = Output::cpp, bool report = true,
                                   std::vector<fs::path>* read = nullptr) {
  if (need_system) {
    const auto system = elaborate(o, read, report);
    if (!system) return std::nullopt;
    return kind == Output::cpp ? system->compilation->emit(system->network)
                               : system->compilation->emit_graph(system->network);
  }
  Compilation c(compile_options(o));
  bool ok = c.load(o.file) && c.check();
  bool has_system = false;
  if (ok) {
    for (const auto& m : c.program().modules) {
      has_system |= m->is_system && m->location.file->display_name() == o.file;
    }
  }
  // A file's own system is elaborated and emitted too, so that its errors are found.
  bool built = true;
  if (ok && has_system) {
    const auto network = c.network();
    if (network) c.emit(*network);
    built = network.has_value();
  }
  if (report) c.diagnostics().print(std::cerr);
  if (c.diagnostics().has_errors() || !built) return std::nullopt;
  return std::string();
}

// `dyson graph`'s own options.
struct GraphOptions {
  bool lowered = false;
  int depth = 0;
  std::string module;
  bool no_legend = false;
};

// The diagram as written (or, with --lowered, the compiler's flat network) in DOT; prints
// diagnostics.
std::optional<std::string> graph_dot(const CommonOptions& o, const GraphOptions& g) {
  if (g.lowered) return compile(o, true, Output::graph);
  Compilation c(compile_options(o));
  std::optional<std::string> dot;
  if (c.load(o.file) && c.check()) {
    dot = c.source_graph(g.module, {g.depth}, {!g.no_legend});
  }
  c.diagnostics().print(std::cerr);
  if (c.diagnostics().has_errors()) return std::nullopt;
  return dot;
}

int write_file(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    return 0;
  }
  const std::string partial = path + ".partial";
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    std::cerr << "dyson: error: cannot write '" << path << "': " << std::strerror(errno) << "\n";
    return 1;
  }
  std::error_code error;
  fs::rename(partial, path, error);
  if (error) {
    std::cerr << "dyson: error: cannot write '" << path << "' (as '" << partial
              << "'): " << error.message() << "\n";
    fs::remove(partial, error);
    return 1;
  }
  return 0;
}

// Writes DOT as is for OUT.dot, else has Graphviz's dot draw it in OUT's format.
int draw_graph(const std::string& dot, const std::string& output) {
  const std::string format =
      fs::path(output).extension().string().substr(fs::path(output).extension().empty() ? 0 : 1);
  if (format == "dot" || format == "gv") return write_file(output, dot);
  const std::string source = output + ".dot.partial";
  if (write_file(source, dot) != 0) return 1;
  int status = 0;
  try {
    status = dyson::compiler::run_process(
        // Absolute paths: a file name that starts with '-' must not read as one of dot's options.
        {"dot", "-T" + (format.empty() ? std::string("svg") : format),
         fs::absolute(source).string(), "-o" + fs::absolute(output).string()});
  } catch (const dyson::compiler::ProcessError&) {
    std::cerr << "dyson: error: Graphviz's `dot` is not installed (Debian: apt-get install "
                 "graphviz); `-o "
              << fs::path(output).replace_extension(".dot").string()
              << "` writes the graph without it\n";
    status = 1;
  }
  std::error_code ec;
  fs::remove(source, ec);
  if (status != 0) std::cerr << "dyson: error: dot could not draw '" << output << "'\n";
  return status == 0 ? 0 : 1;
}

// `dyson emit -o OUTPUT --depfile DEPFILE`: the C++, then what it was made from (on an error in
// the DND, neither: the build system's step fails with the diagnostics).
int emit_with_depfile(const CommonOptions& o, const std::string& output,
                      const std::string& depfile) {
  std::vector<fs::path> read;
  const auto cpp = compile(o, true, Output::cpp, true, &read);
  if (!cpp) return 1;
  const auto text = dyson::compiler::make_depfile(output, read);
  if (!text) {
    std::cerr << "dyson: error: cannot write the depfile '" << depfile
              << "': a path it would list holds a line break\n";
    return 1;
  }
  if (write_file(output, *cpp) != 0) return 1;
  return write_file(depfile, *text);
}

dyson::compiler::SimulatorBuild build(const std::string& cpp, const std::string& file) {
  const auto start = std::chrono::steady_clock::now();
  const std::string name = fs::path(file).stem().string();
  auto result = dyson::compiler::build_simulator(cpp, name.empty() ? "simulator" : name);
  if (!result.reused) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "dyson: compiled " << file << " in " << std::fixed << std::setprecision(2)
              << seconds << " s\n";
  }
  return result;
}

// The command line of `dyson run` for the file of `o` (the sweep's cells' program).
std::vector<std::string> run_command_line(const CommonOptions& o) {
  std::vector<std::string> words{fs::read_symlink("/proc/self/exe").string(), "run",
                                 fs::absolute(o.file).string()};
  if (!o.system.empty()) words.insert(words.end(), {"--system", o.system});
  for (const auto& p : o.library_path) words.insert(words.end(), {"-I", fs::absolute(p).string()});
  return words;
}

// `dyson sweep`'s network: each cell runs `dyson run FILE`, whose JIT finds the code compiled
// here in its cache; with `aot` (or should the JIT refuse it) the simulator built ahead of time.
// The fingerprint is the generated C++'s either way, so that --resume means the same network.
std::optional<dyson::cli::CompiledNetwork> sweep_network(const CommonOptions& o, bool aot,
                                                         bool report) {
  const auto system = elaborate(o, nullptr, report);
  if (!system) return std::nullopt;
  const std::string cpp = system->compilation->emit(system->network);
  dyson::cli::CompiledNetwork network{
      {}, fmt::format("{:016x}", std::hash<std::string>{}(cpp)), o.file, {}};
  if (!aot) {
    if (dyson::cli::jit_compile(system->network, std::cerr)) {
      network.program = run_command_line(o);
      return network;
    }
    std::cerr << "dyson: building it ahead of time instead (as --aot does)\n";
  }
  auto simulator = build(cpp, o.file);
  network.program = {simulator.executable.string()};
  network.program_lease = std::move(simulator.lease);
  return network;
}

// `dyson run` without --aot: the system compiled by the JIT and run in this process; nullopt if
// the JIT refused it (reported), to be built ahead of time instead.
std::optional<int> run_in_process(const CommonOptions& o,
                                  const dyson::runtime::simulation::RunOptions& options) {
  const auto system = elaborate(o);
  if (!system) return 1;
  std::cout.flush();
  const auto status = dyson::cli::run_jit(system->network, options, std::cerr);
  if (!status) std::cerr << "dyson: building it ahead of time instead (as --aot does)\n";
  return status;
}

}  // namespace

namespace {

// `activity` says what is being done, for an internal error's message.
dyson::cli::WatchedBuild watched_build(const CommonOptions& o,
                                       const dyson::runtime::simulation::RunOptions& options,
                                       bool aot);

int dyson_main(int argc, char** argv, std::string& activity) {
  activity = "reading the command line";
  CLI::App app{"Dyson: DND block diagrams compiled into robot simulators", "dyson"};
  app.set_version_flag("--version", std::string("dyson ") + dyson::compiler::kVersion + " (git " +
                                        dyson::compiler::kGitRevision + ")");
  app.require_subcommand(1);

  CommonOptions common;
  std::string output;
  dyson::runtime::simulation::RunOptions run_options;

  auto* check = app.add_subcommand("check", "parse and check a DND file; exit 1 on any error");
  add_common(*check, common);
  auto* emit = app.add_subcommand("emit", "write the C++ generated for a DND system");
  add_common(*emit, common);
  emit->add_option("-o,--output", output, "output file (default: standard output)");
  std::string depfile;
  emit->add_option("--depfile", depfile,
                   "also write a Make-style depfile: the output's dependencies (the DND file, its "
                   "imports, the plants' models), for build systems")
      ->needs(emit->get_option("--output"));
  auto* build_cmd = app.add_subcommand("build", "compile a DND system into a simulator executable");
  add_common(*build_cmd, common);
  build_cmd->add_option("-o,--output", output, "the simulator executable to write")->required();
  auto* graph = app.add_subcommand(
      "graph", "draw a DND system (or a file's modules) as a block diagram (Graphviz)");
  add_common(*graph, common);
  graph->add_option("-o,--output", output, "OUT.svg, .png, .pdf (drawn by dot) or .dot")
      ->required();
  GraphOptions graph_options;
  graph
      ->add_option("--depth", graph_options.depth,
                   "instance levels drawn with their contents; deeper ones are one block "
                   "each (0: every instance one block; -1: all levels)")
      ->capture_default_str();
  graph->add_option("--module", graph_options.module,
                    "draw this module (of the file or its imports) instead of the system");
  graph->add_flag("--no-legend", graph_options.no_legend, "leave the legend out");
  graph->add_flag("--lowered", graph_options.lowered,
                  "draw the compiler's flat network instead (a node per lowered signal)");
  auto* run = app.add_subcommand("run", "compile a DND system (in process, with LLVM) and run it");
  add_common(*run, common);
  dyson::runtime::simulation::add_run_options(*run, run_options);
  bool aot = false;
  run->add_flag("--aot", aot,
                "build a simulator executable with the C++ compiler (cached) and run it, "
                "instead of compiling in process with LLVM");
  bool watch = false;
  run->add_flag("--watch", watch,
                "run again whenever the DND file, an import or the plant's model is saved "
                "(Ctrl-C stops)");

  dyson::cli::SweepCommandOptions sweep_options;
  auto* sweep = dyson::cli::add_sweep_command(app, sweep_options);
  add_common(*sweep, common);

  dyson::cli::DynamicsCommandOptions dynamics_options;
  auto* dynamics = dyson::cli::add_dynamics_command(app, dynamics_options);
  dyson::cli::ViewCommandOptions view_options;
  auto* view = dyson::cli::add_view_command(app, view_options);
  dyson::cli::view::MovieOptions movie_options;
  auto* movie = dyson::cli::add_movie_command(app, movie_options);
  dyson::cli::DiffCommandOptions diff_options;
  auto* diff = dyson::cli::add_diff_command(app, diff_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // `dyson diff` promises exit status 2 on any error, a bad option too (CLI11's own are 100+).
    const int status = app.exit(e);
    return status != 0 && diff->parsed() ? 2 : status;
  }
  for (const CLI::App* command : app.get_subcommands()) {
    activity = "running `dyson " + command->get_name() +
               (common.file.empty() ? std::string() : " " + common.file) + "`";
  }
  if (dynamics->parsed()) {
    return dyson::cli::run_dynamics_command(dynamics_options, std::cout, std::cerr);
  }
  if (diff->parsed()) return dyson::cli::run_diff_command(diff_options, std::cout, std::cerr);
  if (view->parsed()) return dyson::cli::run_view_command(view_options, std::cout, std::cerr);
  if (movie->parsed()) return dyson::cli::run_movie_command(movie_options, std::cout, std::cerr);

  try {
    if (check->parsed()) return compile(common, false) ? 0 : 1;
    if (sweep->parsed()) {
      const auto compile_network = [&](bool report) -> std::optional<dyson::cli::CompiledNetwork> {
        return sweep_network(common, sweep_options.aot, report);
      };
      return dyson::cli::run_sweep_command(sweep_options, compile_network, std::cout, std::cerr);
    }
    if (graph->parsed()) {
      auto dot = graph_dot(common, graph_options);
      return dot ? draw_graph(*dot, output) : 1;
    }
    if (run->parsed() && watch) {
      dyson::runtime::simulation::validate(run_options);
      return dyson::cli::run_watching([&] { return watched_build(common, run_options, aot); },
                                      std::cerr);
    }
    if (run->parsed() && !aot) {
      dyson::runtime::simulation::validate(run_options);
      if (const auto status = run_in_process(common, run_options)) return *status;
    }
    if (emit->parsed() && !depfile.empty()) return emit_with_depfile(common, output, depfile);
    auto cpp = compile(common, true);
    if (!cpp) return 1;
    if (emit->parsed()) return write_file(output, *cpp);
    auto sim = build(*cpp, common.file);
    if (build_cmd->parsed()) {
      const std::string partial = output + ".partial";
      std::error_code ec;
      fs::copy_file(sim.executable, partial, fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::rename(partial, output, ec);
      if (ec) {
        std::cerr << "dyson: error: cannot write '" << output << "': " << ec.message() << "\n";
        return 1;
      }
      return 0;
    }
    // run: hand over to the simulator with the same options.
    dyson::runtime::simulation::validate(run_options);
    std::vector<std::string> words{sim.executable.string()};
    for (auto& w : dyson::runtime::simulation::to_arguments(run_options))
      words.push_back(std::move(w));
    std::vector<char*> args;
    for (auto& w : words) args.push_back(w.data());
    args.push_back(nullptr);
    std::cout.flush();
    execv(args[0], args.data());
    std::cerr << "dyson: error: cannot run '" << words[0] << "': " << std::strerror(errno) << "\n";
    return 1;
  } catch (const dyson::compiler::BuildError& e) {
    std::cerr << "dyson: error: " << e.what() << "\n";
    return 2;
  } catch (const dyson::runtime::RunError& e) {
    std::cerr << "dyson: error: " << e.what() << "\n";
    return 1;
  } catch (const dyson::compiler::InternalError& e) {
    std::cerr << "dyson: " << e.what() << "\nPlease report this as a bug in Dyson.\n";
    return 2;
  }
}

// One compilation for `dyson run --watch`: how to start its run, if the sources compile (else
// their diagnostics, printed), and every file it read, to watch. The JIT compiles in the forked
// child, so that this process never starts LLVM's threads and forks safely.
dyson::cli::WatchedBuild watched_build(const CommonOptions& o,
                                       const dyson::runtime::simulation::RunOptions& options,
                                       bool aot) {
  dyson::cli::WatchedBuild out;
  std::vector<fs::path> read;
  if (aot) {
    try {
      if (const auto cpp = compile(o, true, Output::cpp, true, &read)) {
        // The lease goes with the starter: the simulator stays in the cache until it has run.
        auto simulator = std::make_shared<dyson::compiler::SimulatorBuild>(build(*cpp, o.file));
        auto start = dyson::cli::simulator_process(
            simulator->executable, dyson::runtime::simulation::to_arguments(options));
        out.start = [simulator, start = std::move(start)](std::ostream& err) { return start(err); };
      }
    } catch (const dyson::compiler::BuildError& e) {
      std::cerr << "dyson: error: " << e.what() << "\n";
    }
  } else if (auto system = elaborate(o, &read)) {
    out.start = dyson::cli::forked_run([system, options] {
      return dyson::cli::run_jit(system->network, options, std::cerr).value_or(2);
    });
  }
  std::set<fs::path> sources;  // one entry per file, however its path was written
  for (const auto& p : read) sources.insert(fs::weakly_canonical(p));
  out.sources.assign(sources.begin(), sources.end());
  return out;
}

}  // namespace

// Nothing escapes: an exception no part of Dyson turned into an error of its own is a bug,
// reported with what was being done (exit status 2), never std::terminate.
int main(int argc, char** argv) {
  std::string activity = "starting";
  try {
    return dyson_main(argc, argv, activity);
  } catch (const dyson::runtime::RunError& e) {
    std::cerr << "dyson: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dyson: internal error while " << activity << ": " << e.what()
              << "\nPlease report this as a bug in Dyson.\n";
    return 2;
  } catch (...) {
    std::cerr << "dyson: internal error while " << activity
              << ": an unknown exception\nPlease report this as a bug in Dyson.\n";
    return 2;
  }
}
