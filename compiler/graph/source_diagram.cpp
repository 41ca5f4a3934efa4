// Draws a module's statements in two passes: the first makes a node for every name (signals,
// ports, machine states and outputs, FOX units, instances, the plant), so that the second can
// wire every equation whatever order the source writes them in. Instances are drawn from a
// queue, not by recursion, so the nesting of the source costs no stack.
#include "compiler/graph/source_diagram.hpp"

#include "compiler/graph/drawing_scope.hpp"

#include <boost/variant/get.hpp>

#include <deque>
#include <set>

namespace dyson::compiler::graph {

namespace {

// "n_a = 20, weights = 100000, ..." broken into lines of about `width` characters.
std::string wrapped(const std::vector<std::string>& items, std::size_t width = 40) {
  std::string out, line;
  for (const auto& item : items) {
    if (!line.empty() && line.size() + item.size() + 2 > width) {
      out += (out.empty() ? "" : "\n") + line + ",";
      line.clear();
    }
    line += (line.empty() ? "" : ", ") + item;
  }
  if (!line.empty()) out += (out.empty() ? "" : "\n") + line;
  return out;
}

struct ModuleSyntax {
  const ast::Module* syntax = nullptr;
  const SourceFile* file = nullptr;
};

class SourceDrawing {
 public:
  SourceDrawing(const std::vector<passes::ParsedFile>& files, const ir::Program& program,
                const SourceDiagramOptions& options)
      : program_(program), options_(options) {
    for (const auto& f : files) {
      for (const auto& item : f.syntax.items) {
        if (const auto* m = boost::get<ast::Module>(&item)) {
          modules_.emplace(m->name.name, ModuleSyntax{m, f.source});
        }
      }
    }
  }

  Diagram run(const ir::Module& root) {
    const auto found = modules_.find(root.name);
    if (found == modules_.end()) return diagram_;
    diagram_.title = std::string(root.is_system ? "system " : "module ") + root.name + " (" +
                     found->second.file->display_name() + ")";
    add_root(root, found->second, -1);
    draw_scopes();
    return std::move(diagram_);
  }

  Diagram run(const std::vector<const ir::Module*>& roots, std::string title) {
    diagram_.title = std::move(title);
    // Last first: dot stacks the clusters of a left-to-right diagram from the bottom up in the
    // order they come, and the picture should read top-down in the order the file writes them.
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
      const ir::Module* root = *it;
      const auto found = modules_.find(root->name);
      if (found == modules_.end()) continue;
      Cluster c;
      c.kind = ClusterKind::module;
      c.label = "module " + root->name;
      add_root(*root, found->second, diagram_.add(std::move(c)));
    }
    draw_scopes();
    return std::move(diagram_);
  }

 private:
  // A module drawn at the top of the diagram (in `cluster`, or at the top level for -1), its
  // ports made by declare() like any other declaration.
  void add_root(const ir::Module& root, const ModuleSyntax& syntax, int cluster) {
    DrawingScope top;
    top.syntax = syntax.syntax;
    top.file = syntax.file;
    top.module = &root;
    top.cluster = cluster;
    scopes_.push_back(std::move(top));
    machines_.emplace_back();
  }

  // Every scope, the instances' that drawing them queues included.
  void draw_scopes() {
    for (std::size_t i = 0; i < scopes_.size(); ++i) {
      declare(i);
      connect(i);
    }
  }

  int add_node(NodeKind kind, std::string label, int cluster) {
    return diagram_.add_node(kind, std::move(label), cluster);
  }

  // --- the first pass: a node for every name ---------------------------------------------

  void declare(std::size_t index) {
    DrawingScope& scope = scopes_[index];
    for (const auto& statement : scope.syntax->body) {
      if (const auto* d = boost::get<ast::Declaration>(&statement)) {
        if (scope.names.count(d->name.name)) continue;  // a port its parent made
        const NodeKind kind = d->kind == "input"    ? NodeKind::input
                              : d->kind == "output" ? NodeKind::output
                                                    : NodeKind::signal;
        scope.names[d->name.name] = {add_node(kind, d->name.name, scope.cluster), ""};
      } else if (const auto* i = boost::get<ast::Instance>(&statement)) {
        declare_instance(scope, *i);
      } else if (const auto* p = boost::get<ast::Plant>(&statement)) {
        Node n;
        n.kind = NodeKind::plant;
        n.label = "plant " + p->name.name + "\n" + p->path.text;
        n.cluster = scope.cluster;
        scope.plant = diagram_.add(std::move(n));
        scope.plant_name = p->name.name;
      } else if (const auto* m = boost::get<ast::Machine>(&statement)) {
        declare_machines(index, *m);
      } else if (const auto* f = boost::get<ast::Fox>(&statement)) {
        declare_fox(scope, *f);
      }
    }
  }

  static std::vector<const ast::Declaration*> ports(const ast::Module& m) {
    std::vector<const ast::Declaration*> out;
    for (const auto& statement : m.body) {
      const auto* d = boost::get<ast::Declaration>(&statement);
      if (d && (d->kind == "input" || d->kind == "output")) out.push_back(d);
    }
    return out;
  }

  // An instance: a cluster with its module drawn inside (queued), or, beyond the depth, one
  // block with a port per input and output.
  void declare_instance(DrawingScope& scope, const ast::Instance& instance) {
    const ir::Module* module = program_.find(instance.module.name);
    const auto found = modules_.find(instance.module.name);
    if (!module || found == modules_.end()) return;
    const ModuleSyntax& syntax = found->second;
    std::vector<std::string> parameters;
    if (instance.second) {
      for (std::size_t k = 0; k < instance.first.size(); ++k) {
        const ast::Argument& a = instance.first[k];
        const std::string name =
            a.name ? a.name->name
                   : (k < module->parameters.size() ? module->parameters[k].name : "?");
        parameters.push_back(name + " = " + text_of(*scope.file, a.value, 24));
      }
    }
    InstanceView view;
    view.module = module;
    const bool expand = options_.depth < 0 || scope.depth < options_.depth;
    if (expand) {
      Cluster c;
      c.kind = ClusterKind::instance;
      c.label = instance.name.name + ": " + instance.module.name;
      if (!parameters.empty()) c.label += "\n" + wrapped(parameters);
      c.parent = scope.cluster;
      DrawingScope child;
      child.syntax = syntax.syntax;
      child.file = syntax.file;
      child.module = module;
      child.cluster = diagram_.add(std::move(c));
      child.depth = scope.depth + 1;
      for (const auto* d : ports(*syntax.syntax)) {
        const Endpoint e{add_node(d->kind == "input" ? NodeKind::input : NodeKind::output,
                                  d->name.name, child.cluster),
                         ""};
        child.names[d->name.name] = e;
        view.ports[d->name.name] = e;
      }
      scopes_.push_back(std::move(child));
      machines_.emplace_back();
    } else {
      Node n;
      n.kind = NodeKind::instance;
      n.label = instance.name.name + ": " + instance.module.name;
      if (!parameters.empty()) n.label += "\n" + wrapped(parameters, 32);
      n.cluster = scope.cluster;
      const int node = static_cast<int>(diagram_.nodes.size());
      for (const auto* d : ports(*syntax.syntax)) {
        auto& side = d->kind == "input" ? n.inputs : n.outputs;
        const std::string id = (d->kind == "input" ? "i" : "o") + std::to_string(side.size());
        side.push_back({id, d->name.name});
        view.ports[d->name.name] = {node, id};
      }
      diagram_.add(std::move(n));
    }
    scope.instances[instance.name.name] = std::move(view);
  }

  // A machine and the machines nested in its states, each a dashed cluster with its states,
  // its initial marker, its outputs and its transitions labelled with their guards.
  void declare_machines(std::size_t index, const ast::Machine& outermost) {
    DrawingScope& scope = scopes_[index];
    struct Pending {
      const ast::Machine* machine;
      int parent_cluster;
      int parent_state;  // -1: not nested
    };
    std::vector<Pending> pending{{&outermost, scope.cluster, -1}};
    while (!pending.empty()) {
      const Pending p = pending.back();
      pending.pop_back();
      const ast::Machine& m = *p.machine;
      Cluster c;
      c.kind = ClusterKind::machine;
      c.label = "machine " + m.name.name;
      c.parent = p.parent_cluster;
      const int cluster = diagram_.add(std::move(c));
      const int start = add_node(NodeKind::start, "", cluster);
      if (p.parent_state >= 0) {
        diagram_.edges.push_back({p.parent_state, start, "", "", "runs in", EdgeKind::runs_in});
      }
      std::map<std::string, int, std::less<>> states;
      for (const auto& s : m.states) {
        Node n;
        n.kind = NodeKind::state;
        n.label = s.name.name;
        n.cluster = cluster;
        n.initial = s.name.name == m.initial.name;
        const int node = diagram_.add(std::move(n));
        states[s.name.name] = node;
        scope.names[m.name.name + "." + s.name.name] = {node, ""};
        if (s.name.name == m.initial.name) {
          diagram_.edges.push_back({start, node, "", "", "", EdgeKind::transition});
        }
      }
      for (const auto& member : m.members) {
        if (member.kind != "output") continue;  // its own signals are its internals
        scope.names[m.name.name + "." + member.name.name] = {
            add_node(NodeKind::signal, m.name.name + "." + member.name.name, cluster), ""};
      }
      for (const auto& s : m.states) {
        for (const auto& item : s.items) {
          if (const auto* t = boost::get<ast::Transition>(&item)) {
            const auto to = states.find(t->target.name);
            if (to == states.end()) continue;
            diagram_.edges.push_back({states[s.name.name], to->second, "", "",
                                      t->kind + " " + text_of(*scope.file, t->condition, 32),
                                      EdgeKind::transition});
          } else if (const auto* nested = boost::get<x3::forward_ast<ast::Machine>>(&item)) {
            pending.push_back({&nested->get(), cluster, states[s.name.name]});
          }
        }
      }
      machines_[index].push_back({&m, cluster});
    }
  }

  // A FOX unit: one block, its settings as written, a port per input (with its range and
  // resolution), its gate, hold and error, and its output y.
  void declare_fox(DrawingScope& scope, const ast::Fox& fox) {
    Node n;
    n.kind = NodeKind::fox;
    std::vector<std::string> settings;
    for (const auto& s : fox.settings) {
      settings.push_back((s.name ? s.name->name + " = " : std::string()) +
                         text_of(*scope.file, s.value, 24));
    }
    n.label = "fox " + fox.name.name + (settings.empty() ? "" : "\n" + wrapped(settings));
    n.cluster = scope.cluster;
    for (const auto& item : fox.items) {
      if (const auto* inputs = boost::get<ast::FoxInputs>(&item)) {
        for (const auto& in : inputs->inputs) {
          n.inputs.push_back({"i" + std::to_string(n.inputs.size()),
                              "in [" + text_of(*scope.file, in.min, 12) + ", " +
                                  text_of(*scope.file, in.max, 12) + "] / " +
                                  text_of(*scope.file, in.resolution, 12)});
        }
      } else if (const auto* clause = boost::get<ast::FoxClause>(&item)) {
        n.inputs.push_back({clause->kind, clause->kind});
      }
    }
    n.outputs.push_back({"y", "y"});
    const int node = diagram_.add(std::move(n));
    scope.names[fox.name.name + ".y"] = {node, "y"};
    foxes_[&fox] = node;
  }

  // --- the second pass: every equation wired ---------------------------------------------

  void connect(std::size_t index) {
    DrawingScope& scope = scopes_[index];
    ExpressionBlocks blocks(diagram_, program_, scope);
    for (const auto& statement : scope.syntax->body) {
      if (const auto* d = boost::get<ast::Declaration>(&statement)) {
        if (!d->value) continue;
        const Endpoint to = scope.names[d->name.name];
        blocks.connect(*d->value, to.node, to.port);
      } else if (const auto* e = boost::get<ast::Equation>(&statement)) {
        connect_equation(scope, blocks, *e);
      } else if (const auto* i = boost::get<ast::Instance>(&statement)) {
        connect_instance(scope, blocks, *i);
      } else if (const auto* f = boost::get<ast::Fox>(&statement)) {
        connect_fox(scope, blocks, *f);
      }
    }
    for (const auto& [machine, cluster] : machines_[index]) {
      connect_machine(blocks, *machine, cluster);
    }
  }

  void connect_equation(DrawingScope& scope, ExpressionBlocks& blocks, const ast::Equation& e) {
    const auto& parts = e.target.parts;
    if (parts.size() == 1) {
      const auto to = scope.names.find(parts[0].name);
      if (to != scope.names.end()) blocks.connect(e.value, to->second.node, to->second.port);
      return;
    }
    if (parts[0].name != scope.plant_name || scope.plant < 0) return;
    // An actuator: a port of the plant's block.
    std::string actuator;
    for (std::size_t k = 1; k < parts.size(); ++k) {
      actuator += (k > 1 ? "." : "") + parts[k].name;
    }
    Node& plant = diagram_.nodes[static_cast<std::size_t>(scope.plant)];
    const std::string id = "a" + std::to_string(plant.inputs.size());
    plant.inputs.push_back({id, actuator});
    blocks.connect(e.value, scope.plant, id);
  }

  void connect_instance(DrawingScope& scope, ExpressionBlocks& blocks,
                        const ast::Instance& instance) {
    const auto view = scope.instances.find(instance.name.name);
    const auto syntax = modules_.find(instance.module.name);
    if (view == scope.instances.end() || syntax == modules_.end()) return;
    std::vector<std::string> inputs;
    for (const auto* d : ports(*syntax->second.syntax)) {
      if (d->kind == "input") inputs.push_back(d->name.name);
    }
    const auto& arguments = instance.second ? *instance.second : instance.first;
    for (std::size_t k = 0; k < arguments.size(); ++k) {
      const ast::Argument& a = arguments[k];
      const std::string name = a.name ? a.name->name : (k < inputs.size() ? inputs[k] : "");
      const auto port = view->second.ports.find(name);
      if (port == view->second.ports.end()) continue;
      blocks.connect(a.value, port->second.node, port->second.port);
    }
  }

  void connect_fox(DrawingScope&, ExpressionBlocks& blocks, const ast::Fox& fox) {
    const int node = foxes_[&fox];
    int k = 0;
    for (const auto& item : fox.items) {
      if (const auto* inputs = boost::get<ast::FoxInputs>(&item)) {
        for (const auto& in : inputs->inputs) {
          blocks.connect(in.value, node, "i" + std::to_string(k++));
        }
      } else if (const auto* clause = boost::get<ast::FoxClause>(&item)) {
        ++k;
        const EdgeKind kind = clause->kind == "error" ? EdgeKind::error : EdgeKind::control;
        blocks.connect(clause->value, node, clause->kind, "", kind);
      }
    }
  }

  // What a machine reads (its guards, entry actions, state equations and initial values),
  // each wired once to the machine's border: its logic is drawn as its states.
  void connect_machine(ExpressionBlocks& blocks, const ast::Machine& m, int cluster) {
    std::vector<Endpoint> read;
    for (const auto& member : m.members) {
      if (member.value) blocks.reads(*member.value, read);
    }
    for (const auto& s : m.states) {
      for (const auto& item : s.items) {
        if (const auto* t = boost::get<ast::Transition>(&item)) {
          blocks.reads(t->condition, read);
        } else if (const auto* e = boost::get<ast::Equation>(&item)) {
          blocks.reads(e->value, read);
        } else if (const auto* entry = boost::get<ast::EntryAction>(&item)) {
          for (const auto& a : entry->assignments) blocks.reads(a.value, read);
        }
      }
    }
    std::set<std::pair<int, std::string>> wired;
    for (const Endpoint& e : read) {
      if (inside(e.node, cluster) || !wired.insert({e.node, e.port}).second) continue;
      Edge edge;
      edge.from = e.node;
      edge.from_port = e.port;
      edge.to = e.node;  // unused: the edge ends at the cluster
      edge.to_cluster = cluster;
      diagram_.edges.push_back(std::move(edge));
    }
  }

  // Whether a node is drawn in `cluster` or in a cluster nested in it.
  bool inside(int node, int cluster) const {
    for (int c = diagram_.nodes[static_cast<std::size_t>(node)].cluster; c >= 0;
         c = diagram_.clusters[static_cast<std::size_t>(c)].parent) {
      if (c == cluster) return true;
    }
    return false;
  }

  const ir::Program& program_;
  const SourceDiagramOptions& options_;
  std::map<std::string, ModuleSyntax, std::less<>> modules_;
  Diagram diagram_;
  std::deque<DrawingScope> scopes_;
  // Per scope: its machines (nested ones included) and their clusters, for the second pass.
  std::deque<std::vector<std::pair<const ast::Machine*, int>>> machines_;
  std::map<const ast::Fox*, int> foxes_;
};

}  // namespace

Diagram source_diagram(const std::vector<passes::ParsedFile>& files, const ir::Program& program,
                       const ir::Module& root, const SourceDiagramOptions& options) {
  return SourceDrawing(files, program, options).run(root);
}

Diagram modules_diagram(const std::vector<passes::ParsedFile>& files, const ir::Program& program,
                        const std::vector<const ir::Module*>& modules, std::string title,
                        const SourceDiagramOptions& options) {
  return SourceDrawing(files, program, options).run(modules, std::move(title));
}

}  // namespace dyson::compiler::graph
