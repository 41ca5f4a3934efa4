#include "compiler/graph/dot_writer.hpp"

#include <array>
#include <set>
#include <sstream>

namespace dyson::compiler::graph {

namespace {

// A DOT quoted string's contents: quotes and backslashes escaped, "\n" as DOT's centred line
// break, other control characters as spaces.
std::string quoted(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

// The text of an HTML-like label's cell.
std::string html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += "<BR/>"; break;
      default: out += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    }
  }
  return out;
}

struct Style {
  const char* attributes;  // DOT node attributes, without the label
  const char* legend;      // what the legend says of it
  const char* sample;      // the legend's sample text
  const char* fill;        // the legend sample's colour
};

Style style_of(NodeKind kind) {
  switch (kind) {
    case NodeKind::input:
      return {"shape=cds, style=filled, fillcolor=\"#dbe9f7\"", "input", "in", "#dbe9f7"};
    case NodeKind::output:
      return {"shape=cds, style=filled, fillcolor=\"#d6ead0\"", "output", "out", "#d6ead0"};
    case NodeKind::signal:
      return {"shape=plaintext, fontcolor=\"#333333\"", "named signal", "name", "#ffffff"};
    case NodeKind::constant:
      return {"shape=box, style=filled, fillcolor=\"#ffffff\", color=\"#aaaaaa\"",
              "constant or parameter", "k", "#ffffff"};
    case NodeKind::time:
      return {"shape=box, style=filled, fillcolor=\"#ffffff\", color=\"#aaaaaa\"",
              "simulation time", "time", "#ffffff"};
    case NodeKind::sum:
      return {"shape=circle, fixedsize=true, width=0.4, fontsize=14", "sum (edge signs)", "&#931;",
              "#f5f5f5"};
    case NodeKind::product:
      return {"shape=circle, fixedsize=true, width=0.4, fontsize=14",
              "product (x multiplies, / divides)", "&#215;", "#f5f5f5"};
    case NodeKind::gain:
      return {"shape=triangle, orientation=270, style=filled, fillcolor=\"#f5f5f5\", margin=0",
              "gain: times a constant", "&#215; k", "#f5f5f5"};
    case NodeKind::function:
      return {"shape=box, style=\"rounded,filled\", fillcolor=\"#f5f5f5\"", "function", "sin",
              "#f5f5f5"};
    case NodeKind::comparison:
      return {"shape=hexagon, style=filled, fillcolor=\"#fdf1e0\"", "comparison (bool)", "&gt; c",
              "#fdf1e0"};
    case NodeKind::logic:
      return {"shape=box, style=\"rounded,filled\", fillcolor=\"#efe7f7\"", "logic (bool)", "and",
              "#efe7f7"};
    case NodeKind::select:
      return {"shape=invtrapezium, orientation=90, style=filled, fillcolor=\"#efe7f7\"",
              "switch: if (dashed) then / else", "if", "#efe7f7"};
    case NodeKind::integrator:
      return {"shape=box, style=filled, fillcolor=\"#dbe9f7\"", "integrator (continuous state)",
              "&#8747;", "#dbe9f7"};
    case NodeKind::delay:
      return {"shape=box, style=filled, fillcolor=\"#fbeed5\"", "pre: the value one step before",
              "pre", "#fbeed5"};
    case NodeKind::edge:
      return {"shape=box, style=filled, fillcolor=\"#fbeed5\"", "edge trigger (bool)", "rising",
              "#fbeed5"};
    case NodeKind::hold:
      return {"shape=box, style=filled, fillcolor=\"#fbeed5\"", "sample and hold, gate", "hold",
              "#fbeed5"};
    case NodeKind::timer:
      return {"shape=box, style=filled, fillcolor=\"#fbeed5\"", "timer", "since", "#fbeed5"};
    case NodeKind::lookup:
      return {"shape=box3d, style=filled, fillcolor=\"#ffffff\"", "lookup table", "lookup",
              "#ffffff"};
    case NodeKind::fox:
      return {"shape=none, margin=0", "FOX learning unit (red: its error)", "fox", "#f7dce6"};
    case NodeKind::instance:
      return {"shape=none, margin=0", "instance of a module, as one block", "Module", "#eeeeee"};
    case NodeKind::plant:
      return {"shape=none, margin=0", "plant: actuators in, sensors out", "plant", "#e3f1df"};
    case NodeKind::state:
      return {"shape=ellipse, style=filled, fillcolor=\"#fff3d6\"",
              "machine state (double: initial)", "state", "#fff3d6"};
    case NodeKind::start: return {"shape=point, width=0.08", nullptr, nullptr, nullptr};
  }
  return {"shape=box", nullptr, nullptr, nullptr};
}

const char* table_fill(NodeKind kind) {
  switch (kind) {
    case NodeKind::fox: return "#f7dce6";
    case NodeKind::plant: return "#e3f1df";
    default: return "#eeeeee";
  }
}

// An instance, FOX unit or plant: its inputs down the left, its name in the middle, its outputs
// down the right, each port a cell that edges attach to.
std::string table_label(const Node& node) {
  std::ostringstream out;
  out << "<<TABLE BORDER=\"1\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"3\" BGCOLOR=\""
      << table_fill(node.kind) << "\"><TR>";
  const auto column = [&](const std::vector<Port>& ports, const char* align) {
    if (ports.empty()) return;
    out << "<TD><TABLE BORDER=\"0\" CELLBORDER=\"1\" CELLSPACING=\"0\" CELLPADDING=\"2\">";
    for (const auto& p : ports) {
      out << "<TR><TD PORT=\"" << p.id << "\" ALIGN=\"" << align << "\" BGCOLOR=\"#ffffff\">"
          << "<FONT POINT-SIZE=\"8\">" << html(p.label) << "</FONT></TD></TR>";
    }
    out << "</TABLE></TD>";
  };
  column(node.inputs, "LEFT");
  out << "<TD>" << html(node.label) << "</TD>";
  column(node.outputs, "RIGHT");
  out << "</TR></TABLE>>";
  return out.str();
}

bool is_table(NodeKind kind) {
  return kind == NodeKind::fox || kind == NodeKind::instance || kind == NodeKind::plant;
}

const char* edge_style(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::signal: return "";
    case EdgeKind::control: return ", style=dashed, color=\"#7a5ea8\", fontcolor=\"#5b4380\"";
    case EdgeKind::error: return ", color=\"#c0392b\", fontcolor=\"#c0392b\", penwidth=1.5";
    case EdgeKind::transition: return ", color=\"#c58b00\", fontcolor=\"#8a6100\"";
    case EdgeKind::runs_in: return ", style=dotted, arrowhead=none, color=\"#c58b00\"";
  }
  return "";
}

const char* cluster_style(ClusterKind kind) {
  switch (kind) {
    case ClusterKind::machine: return "fontsize=10; style=\"rounded,dashed\"; color=\"#c58b00\";";
    // A module of a file drawn beside the others: a frame that stands out from its instances'.
    case ClusterKind::module: return "fontsize=12; style=rounded; color=\"#555555\"; penwidth=1.5;";
    case ClusterKind::system:
    case ClusterKind::instance: return "fontsize=10; style=rounded; color=\"#999999\";";
  }
  return "fontsize=10;";
}

class Writer {
 public:
  Writer(const Diagram& diagram, const DotOptions& options)
      : diagram_(diagram),
        options_(options),
        members_(diagram.clusters.size()),
        children_(diagram.clusters.size()),
        anchor_(diagram.clusters.size(), -1) {}

  std::string run() {
    out_ << "digraph \"" << quoted(diagram_.title) << "\" {\n"
         << "  graph [rankdir=LR, compound=true, newrank=true, fontname=\"Helvetica\", "
            "fontsize=12, labelloc=t, nodesep=0.25, ranksep=0.4, label=\""
         << quoted(diagram_.title) << "\"];\n"
         << "  node [fontname=\"Helvetica\", fontsize=10];\n"
         << "  edge [color=\"#555555\", arrowsize=0.7, fontname=\"Helvetica\", fontsize=8];\n";
    std::vector<int> top;
    for (std::size_t i = 0; i < diagram_.nodes.size(); ++i) {
      const int c = diagram_.nodes[i].cluster;
      (c < 0 ? top : members_[static_cast<std::size_t>(c)]).push_back(static_cast<int>(i));
    }
    std::vector<int> roots;
    for (std::size_t k = 0; k < diagram_.clusters.size(); ++k) {
      const int p = diagram_.clusters[k].parent;
      (p < 0 ? roots : children_[static_cast<std::size_t>(p)]).push_back(static_cast<int>(k));
    }
    for (int i : top) node(i, "  ");
    clusters(roots);
    edges();
    if (options_.legend) legend();
    out_ << "}\n";
    return out_.str();
  }

 private:
  void node(int i, const std::string& indent) {
    const Node& n = diagram_.nodes[static_cast<std::size_t>(i)];
    used_.insert(n.kind);
    out_ << indent << "n" << i << " [" << style_of(n.kind).attributes;
    if (is_table(n.kind)) {
      out_ << ", label=" << table_label(n);
    } else {
      out_ << ", label=\"" << quoted(n.label) << "\"";
    }
    if (n.initial) out_ << ", peripheries=2";
    out_ << "];\n";
  }

  // The clusters as nested subgraphs, depth first without recursion (instances nest as deeply
  // as the source does).
  void clusters(const std::vector<int>& roots) {
    struct Open {
      int cluster;
      std::size_t next_child;
      std::size_t depth;  // 1: a root
    };
    std::vector<Open> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, 0, 1});
    std::vector<bool> opened(diagram_.clusters.size(), false);
    while (!stack.empty()) {
      Open& top = stack.back();
      const auto k = static_cast<std::size_t>(top.cluster);
      const std::string indent(2 * top.depth, ' ');
      if (!opened[k]) {
        opened[k] = true;
        const Cluster& c = diagram_.clusters[k];
        out_ << indent << "subgraph cluster_" << k << " {\n"
             << indent << "  label=\"" << quoted(c.label) << "\"; " << cluster_style(c.kind)
             << "\n";
        for (int i : members_[k]) {
          node(i, indent + "  ");
          if (anchor_[k] < 0 ||
              diagram_.nodes[static_cast<std::size_t>(i)].kind == NodeKind::start) {
            anchor_[k] = i;
          }
        }
        if (members_[k].empty()) {  // an edge that ends at a cluster needs a node inside it
          out_ << indent << "  c" << k << "_anchor [shape=point, style=invis];\n";
        }
      }
      if (top.next_child < children_[k].size()) {
        const int child = children_[k][top.next_child++];
        stack.push_back({child, 0, top.depth + 1});
        continue;
      }
      out_ << indent << "}\n";
      stack.pop_back();
    }
  }

  std::string endpoint(int node, const std::string& port) const {
    std::string s = "n" + std::to_string(node);
    if (!port.empty()) s += ":" + port;
    return s;
  }

  void edges() {
    for (const Edge& e : diagram_.edges) {
      const Node& from = diagram_.nodes[static_cast<std::size_t>(e.from)];
      const Node& to = diagram_.nodes[static_cast<std::size_t>(e.to)];
      out_ << "  " << endpoint(e.from, e.from_port.empty() ? "" : e.from_port + ":e") << " -> ";
      if (e.to_cluster >= 0) {
        const int a = anchor_[static_cast<std::size_t>(e.to_cluster)];
        out_ << (a >= 0 ? "n" + std::to_string(a) : "c" + std::to_string(e.to_cluster) + "_anchor")
             << " [lhead=cluster_" << e.to_cluster;
      } else {
        out_ << endpoint(e.to, e.to_port.empty() ? "" : e.to_port + ":w") << " [";
      }
      out_ << (e.to_cluster >= 0 ? ", " : "") << "label=\"" << quoted(e.label) << "\""
           << edge_style(e.kind);
      if (e.kind == EdgeKind::signal &&
          (from.kind == NodeKind::plant || to.kind == NodeKind::plant)) {
        out_ << ", color=\"#3c8d2f\"";
      }
      out_ << "];\n";
    }
  }

  // One table: a sample of each kind of block the picture uses, and what it is.
  void legend() {
    out_ << "  subgraph cluster_legend {\n    label=\"Legend\"; fontsize=10; style=rounded; "
            "color=\"#cccccc\";\n    legend [shape=none, margin=0, label=<<TABLE BORDER=\"0\" "
            "CELLBORDER=\"1\" CELLSPACING=\"0\" CELLPADDING=\"3\">";
    for (const NodeKind kind : used_) {
      const Style s = style_of(kind);
      if (!s.legend) continue;
      out_ << "<TR><TD BGCOLOR=\"" << s.fill << "\"><FONT POINT-SIZE=\"9\">" << s.sample
           << "</FONT></TD><TD ALIGN=\"LEFT\"><FONT POINT-SIZE=\"9\">" << html(s.legend)
           << "</FONT></TD></TR>";
    }
    struct Line {
      EdgeKind kind;
      const char* colour;
      const char* text;
    };
    const std::array<Line, 3> lines{{
        {EdgeKind::control, "#7a5ea8", "dashed: a condition, event or gate"},
        {EdgeKind::error, "#c0392b", "red: a FOX unit's error"},
        {EdgeKind::transition, "#c58b00", "orange: a transition and its guard"},
    }};
    std::set<EdgeKind> kinds;
    for (const Edge& e : diagram_.edges) kinds.insert(e.kind);
    for (const auto& [kind, colour, text] : lines) {
      if (!kinds.count(kind)) continue;
      out_ << "<TR><TD><FONT COLOR=\"" << colour << "\">&#8594;</FONT></TD><TD ALIGN=\"LEFT\">"
           << "<FONT POINT-SIZE=\"9\">" << text << "</FONT></TD></TR>";
    }
    out_ << "</TABLE>>];\n  }\n";
  }

  const Diagram& diagram_;
  const DotOptions& options_;
  std::ostringstream out_;
  std::vector<std::vector<int>> members_, children_;
  std::vector<int> anchor_;  // per cluster: the node its border edges point at
  std::set<NodeKind> used_;
};

}  // namespace

std::string write_dot(const Diagram& diagram, const DotOptions& options) {
  return Writer(diagram, options).run();
}

}  // namespace dyson::compiler::graph
