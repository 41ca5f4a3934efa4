// Internal to graph/: one drawn module instance (its names and where each is drawn), and the
// drawing of expressions into blocks (graph/expression_blocks.cpp) that the module drawing
// (graph/source_diagram.cpp) calls for every equation.
#pragma once

#include "compiler/graph/diagram.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/parser/ast.hpp"
#include "compiler/source.hpp"

#include <map>
#include <string>
#include <unordered_map>

namespace dyson::compiler::graph {

namespace x3 = boost::spirit::x3;

// Where a value comes from: a node, and its output port for table blocks.
struct Endpoint {
  int node = -1;
  std::string port;
  bool valid() const { return node >= 0; }
};

// An instance as its parent sees it: its ports, each an endpoint (the input and output nodes of
// its cluster when expanded, the ports of its one block when collapsed).
struct InstanceView {
  const ir::Module* module = nullptr;
  std::map<std::string, Endpoint, std::less<>> ports;
};

// One module as drawn at one place of the diagram.
struct DrawingScope {
  const ast::Module* syntax = nullptr;
  const SourceFile* file = nullptr;
  const ir::Module* module = nullptr;
  int cluster = -1;  // where its blocks go; -1: the top level
  int depth = 0;     // instance levels above it
  // Bare names: inputs, outputs, signals; dotted ones: a machine's outputs and states
  // ("leg.gain", "leg.thrust") and FOX outputs ("k1_unit.y").
  std::map<std::string, Endpoint, std::less<>> names;
  std::map<std::string, InstanceView, std::less<>> instances;
  std::string plant_name;  // the system's plant, if any
  int plant = -1;          // its node
  int time = -1;           // its `time` node, once read
};

// The text of a node as written, whitespace runs as one space, at most `limit` characters.
std::string text_of(const SourceFile& file, const x3::position_tagged& node,
                    std::size_t limit = 48);
const x3::position_tagged& tagged(const ast::Operand& operand);

// Draws the blocks of expressions in one scope.
class ExpressionBlocks {
 public:
  ExpressionBlocks(Diagram& diagram, const ir::Program& program, DrawingScope& scope)
      : diagram_(diagram), program_(program), scope_(scope) {}

  // The blocks that compute `e`; the endpoint of its value.
  Endpoint value(const ast::Expression& e);
  // Draws `e` and wires its value into `to` (a port of it, with a label and kind).
  void connect(const ast::Expression& e, int to, const std::string& to_port = "",
               const std::string& label = "", EdgeKind kind = EdgeKind::signal);
  // The value of a name, or an invalid endpoint if it is no signal (a parameter, a constant).
  Endpoint resolve(const ast::Path& path);
  // Whether `e` is constant during a run: numbers, parameters, file constants and functions of
  // them. Such expressions are drawn as one constant block with their text.
  bool is_static(const ast::Expression& e) const;
  bool is_static(const ast::Operand& o) const;
  // Every endpoint `e` reads (for a machine, whose logic is drawn as its states).
  void reads(const ast::Expression& e, std::vector<Endpoint>& out);

  void wire(const Endpoint& from, int to, const std::string& to_port = "",
            const std::string& label = "", EdgeKind kind = EdgeKind::signal);

 private:
  Endpoint operand(const ast::Operand& o);
  Endpoint chain(const ast::Expression& e);
  Endpoint call(const ast::Call& c);
  Endpoint constant(const x3::position_tagged& where);
  int block(NodeKind kind, std::string label);
  bool static_path(const ast::Path& path) const;

  Diagram& diagram_;
  const ir::Program& program_;
  DrawingScope& scope_;
  mutable std::unordered_map<const ast::Expression*, bool> static_;  // is_static's answers
};

}  // namespace dyson::compiler::graph
