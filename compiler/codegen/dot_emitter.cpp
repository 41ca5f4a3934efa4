#include "compiler/codegen/dot_emitter.hpp"

#include "compiler/ir/print.hpp"

#include <map>
#include <set>
#include <sstream>

namespace dyson::compiler::codegen {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string shorten(std::string s, std::size_t limit = 48) {
  if (s.size() > limit) s = s.substr(0, limit - 3) + "...";
  return s;
}

std::string last_part(const std::string& name, const std::string& prefix) {
  return name.substr(prefix.size());
}

class DotEmitter {
 public:
  explicit DotEmitter(const ir::Network& network) : network_(network) {}

  std::string run() {
    out_ << "digraph \"" << escape(network_.name) << "\" {\n"
         << "  graph [rankdir=LR, fontname=\"Helvetica\", fontsize=12, labelloc=t, label=\"system "
         << escape(network_.name) << " (" << escape(network_.location.file->display_name())
         << ")\"];\n"
         << "  node [shape=box, style=\"rounded,filled\", fillcolor=\"#f5f5f5\", "
            "fontname=\"Helvetica\", fontsize=10];\n"
         << "  edge [color=\"#555555\", arrowsize=0.7];\n";
    nodes();
    edges();
    out_ << "}\n";
    return out_.str();
  }

 private:
  // Which state or discrete block a signal shows, if it is one.
  void classify(int i, const ir::Expr& e) {
    ir::for_each_ref(e, [&](const ir::Ref& r) {
      if (r.kind == ir::RefKind::state) integrator_of_[i] = r.index;
      if (r.kind == ir::RefKind::discrete) discrete_of_[i].insert(r.index);
      if (r.kind == ir::RefKind::sensor) reads_plant_.insert(i);
    });
  }

  void node(int i, const std::string& indent) {
    const auto& s = network_.signals[static_cast<std::size_t>(i)];
    std::string label = last_part(s.name, s.instance);
    std::string shape;
    if (s.definition) {
      classify(i, *s.definition);
      if (integrator_of_.count(i)) {
        label += "\\n= integrate(" +
                 escape(shorten(ir::to_dnd(
                     *network_.states[static_cast<std::size_t>(integrator_of_[i])].derivative,
                     network_))) +
                 ")";
        shape = ", fillcolor=\"#dbe9f7\"";
      } else {
        label += "\\n= " + escape(shorten(ir::to_dnd(*s.definition, network_)));
        if (discrete_of_.count(i)) shape = ", fillcolor=\"#fbeed5\"";
      }
    }
    out_ << indent << "s" << i << " [label=\"" << label << "\"" << shape << "];\n";
  }

  void nodes() {
    // Instance clusters, nested: signals grouped by their instance path.
    std::map<std::string, std::vector<int>> by_instance;
    for (std::size_t i = 0; i < network_.signals.size(); ++i) {
      by_instance[network_.signals[i].instance].push_back(static_cast<int>(i));
    }
    std::set<std::string> paths;
    for (const auto& [path, members] : by_instance) {
      for (std::size_t dot = path.find('.'); dot != std::string::npos;
           dot = path.find('.', dot + 1)) {
        paths.insert(path.substr(0, dot + 1));
      }
    }
    assign_machine_members(by_instance);
    for (int i : by_instance[""]) node(i, "  ");
    emit_machines("", "", "  ");
    emit_clusters("", paths, by_instance, "  ");
    if (network_.plant) {
      out_ << "  plant [shape=box3d, style=filled, fillcolor=\"#e3f1df\", label=\"plant "
           << escape(network_.plant->name) << "\\n"
           << escape(network_.plant->model_display_path) << "\"];\n";
    }
  }

  void emit_clusters(const std::string& parent, const std::set<std::string>& paths,
                     std::map<std::string, std::vector<int>>& by_instance,
                     const std::string& indent) {
    for (const auto& path : paths) {
      // Direct children of `parent` only: "a." under "", "a.b." under "a.".
      if (path.size() <= parent.size() || path.compare(0, parent.size(), parent) != 0) continue;
      if (path.find('.', parent.size()) != path.size() - 1) continue;
      const auto& members = by_instance[path];
      const std::string module =
          members.empty() ? "" : network_.signals[static_cast<std::size_t>(members[0])].module;
      out_ << indent << "subgraph \"cluster_" << escape(path) << "\" {\n"
           << indent << "  label=\"" << escape(path.substr(0, path.size() - 1)) << ": "
           << escape(module) << "\"; style=rounded; color=\"#999999\";\n";
      for (int i : members) node(i, indent + "  ");
      emit_machines(path, "", indent + "  ");
      emit_clusters(path, paths, by_instance, indent + "  ");
      out_ << indent << "}\n";
    }
  }

  // A machine's signals ("leg.gain", "leg.next") are drawn in its cluster, not its instance's.
  void assign_machine_members(std::map<std::string, std::vector<int>>& by_instance) {
    for (std::size_t k = 0; k < network_.machines.size(); ++k) {
      const auto& m = network_.machines[k];
      auto& members = by_instance[m.instance];
      const std::string prefix = m.instance + m.diagram.name + ".";
      std::vector<int> kept;
      for (int i : members) {
        if (network_.signals[static_cast<std::size_t>(i)].name.rfind(prefix, 0) == 0) {
          machine_members_[k].push_back(i);
        } else {
          kept.push_back(i);
        }
      }
      members = std::move(kept);
    }
  }

  // The state diagrams of the machines of instance `path` whose parent machine is `parent`
  // (nested machines inside their parent's cluster): states as ellipses, the initial one doubled
  // and pointed at, transitions labelled with their guards.
  void emit_machines(const std::string& path, const std::string& parent,
                     const std::string& indent) {
    for (std::size_t k = 0; k < network_.machines.size(); ++k) {
      const auto& m = network_.machines[k];
      if (m.instance != path || m.diagram.parent != parent) continue;
      const std::string id = "m" + std::to_string(k) + "_";
      out_ << indent << "subgraph \"cluster_" << escape(path + m.diagram.name) << "\" {\n"
           << indent << "  label=\"machine " << escape(m.diagram.name)
           << "\"; style=\"rounded,dashed\"; color=\"#c58b00\";\n";
      out_ << indent << "  " << id << "start [shape=point, width=0.08];\n";
      for (std::size_t j = 0; j < m.diagram.states.size(); ++j) {
        out_ << indent << "  " << id << j << " [shape=ellipse, style=filled, "
             << "fillcolor=\"#fff3d6\", label=\"" << escape(m.diagram.states[j]) << "\""
             << (static_cast<int>(j) == m.diagram.initial ? ", peripheries=2" : "") << "];\n";
      }
      for (int i : machine_members_[k]) node(i, indent + "  ");
      emit_machines(path, m.diagram.name, indent + "  ");
      out_ << indent << "}\n";
      machine_edges_ << "  " << id << "start -> " << id << m.diagram.initial
                     << " [color=\"#c58b00\"];\n";
      for (const auto& t : m.diagram.transitions) {
        machine_edges_ << "  " << id << t.from << " -> " << id << t.to << " [label=\""
                       << escape(shorten(t.label, 32))
                       << "\", fontsize=8, color=\"#c58b00\", fontcolor=\"#8a6100\"];\n";
      }
      if (!m.diagram.parent.empty()) {  // where a nested machine runs: its parent's state
        for (std::size_t p = 0; p < network_.machines.size(); ++p) {
          const auto& q = network_.machines[p];
          if (q.instance != path || q.diagram.name != m.diagram.parent) continue;
          machine_edges_ << "  m" << p << "_" << m.diagram.parent_state << " -> " << id
                         << "start [style=dotted, arrowhead=none, color=\"#c58b00\", "
                            "label=\"runs in\", fontsize=8];\n";
        }
      }
    }
  }

  void edges_from(const ir::Expr& e, int to, const char* style) {
    std::set<int> from;
    ir::for_each_ref(e, [&](const ir::Ref& r) {
      if (r.kind == ir::RefKind::signal) from.insert(r.index);
    });
    for (int f : from) out_ << "  s" << f << " -> s" << to << style << ";\n";
  }

  void edges() {
    for (std::size_t i = 0; i < network_.signals.size(); ++i) {
      const auto& s = network_.signals[i];
      const int to = static_cast<int>(i);
      if (s.definition) edges_from(*s.definition, to, "");
      if (integrator_of_.count(to)) {
        const auto& state = network_.states[static_cast<std::size_t>(integrator_of_[to])];
        edges_from(*state.derivative, to, " [style=dashed, label=\"d/dt\", fontsize=8]");
      }
      if (discrete_of_.count(to)) {
        for (int d : discrete_of_[to]) {
          const auto& block = network_.discrete_states[static_cast<std::size_t>(d)];
          edges_from(*block.next, to, " [style=dashed]");
          if (block.when) edges_from(*block.when, to, " [style=dashed, arrowhead=odot]");
        }
      }
      if (reads_plant_.count(to)) out_ << "  plant -> s" << to << " [color=\"#3c8d2f\"];\n";
    }
    out_ << machine_edges_.str();
    if (network_.plant) {
      for (const auto& a : network_.actuators) {
        std::set<int> from;
        ir::for_each_ref(*a.value, [&](const ir::Ref& r) {
          if (r.kind == ir::RefKind::signal) from.insert(r.index);
        });
        for (int f : from) {
          out_ << "  s" << f << " -> plant [color=\"#3c8d2f\", label=\"" << escape(a.name)
               << "\", fontsize=8];\n";
        }
      }
    }
  }

  const ir::Network& network_;
  std::ostringstream out_;
  std::map<int, int> integrator_of_;
  std::map<int, std::set<int>> discrete_of_;
  std::set<int> reads_plant_;
  std::map<std::size_t, std::vector<int>> machine_members_;  // per network_.machines entry
  std::ostringstream machine_edges_;
};

}  // namespace

std::string emit_dot(const ir::Network& network) {
  return DotEmitter(network).run();
}

}  // namespace dyson::compiler::codegen
