// The block diagram of a DND system as it is written (`dyson graph`): blocks, the wires between
// them and the clusters that group them (instances, state machines). Built from the syntax tree
// by graph/source_diagram, drawn as Graphviz DOT by graph/dot_writer; the two meet only here.
#pragma once

#include <string>
#include <vector>

namespace dyson::compiler::graph {

// What a node stands for; the writer gives each its shape, colour and legend entry.
enum class NodeKind {
  input,       // a module's input port
  output,      // a module's output port
  signal,      // a named signal (a wire's name)
  constant,    // a parameter, a file constant or a literal, by name or as written
  time,        // the simulation time
  sum,         // a + b - c
  product,     // a * b / c
  gain,        // k * x: one signal scaled by a constant
  function,    // sin, atan2, max, ... and the operators without a block of their own (^, %)
  comparison,  // a > b
  logic,       // and, or, not
  select,      // if c then a else b: a switch, c its control input
  integrator,  // integrate(u, init = ...)
  delay,       // pre(x): the value at the previous step boundary
  edge,        // rising, falling, edge
  hold,        // hold(x, when = e): sample and hold; gate(x, when = c)
  timer,       // since, pulse, after
  lookup,      // lookup(x, [breakpoints], [values])
  fox,         // a FOX learning unit
  instance,    // an instance drawn as one block (beyond --depth)
  plant,       // the robot model: actuators in, sensors out
  state,       // a state of a machine
  start,       // a machine's initial-state marker
};

// A node's port, for the blocks drawn as a table (instances, FOX units, the plant): `id` names
// it in edges, `label` is what the picture shows.
struct Port {
  std::string id;
  std::string label;
};

struct Node {
  NodeKind kind = NodeKind::signal;
  std::string label;                  // the block's text; "\n" breaks lines
  int cluster = -1;                   // the innermost cluster it is drawn in; -1: the top level
  std::vector<Port> inputs, outputs;  // only for the table blocks
  bool initial = false;               // a state: the machine's initial one
};

enum class EdgeKind {
  signal,      // a value flowing into a block
  control,     // a condition, an event, a gate: when, not what
  error,       // a FOX unit's error, what it learns from
  transition,  // a machine's transition, labelled with its guard
  runs_in,     // a nested machine runs in its parent's state
};

struct Edge {
  int from = 0, to = 0;
  std::string from_port, to_port;  // Port::id, for table blocks; "" otherwise
  std::string label;               // "+", "-", "then", "when", a guard
  EdgeKind kind = EdgeKind::signal;
  int to_cluster = -1;  // >= 0: the edge ends at this cluster's border (a machine that reads it)
};

// module: one of the modules of a file without a system, each drawn on its own beside the others.
enum class ClusterKind { system, module, instance, machine };

struct Cluster {
  ClusterKind kind = ClusterKind::instance;
  std::string label;
  int parent = -1;
};

struct Diagram {
  std::string title;
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  std::vector<Cluster> clusters;

  int add_node(NodeKind kind, std::string label, int cluster) {
    Node n;
    n.kind = kind;
    n.label = std::move(label);
    n.cluster = cluster;
    return add(std::move(n));
  }
  int add(Node node) {
    nodes.push_back(std::move(node));
    return static_cast<int>(nodes.size()) - 1;
  }
  int add(Cluster cluster) {
    clusters.push_back(std::move(cluster));
    return static_cast<int>(clusters.size()) - 1;
  }
};

}  // namespace dyson::compiler::graph
