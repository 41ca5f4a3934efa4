// Internal to passes/lower: a module's names (its scope) and the lowering of expressions.
#pragma once

#include "compiler/diagnostics.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/parser/ast.hpp"
#include "compiler/passes/lower.hpp"

#include <map>
#include <optional>
#include <set>
#include <string>

namespace dyson::compiler::passes {

namespace x3 = boost::spirit::x3;

SourceLocation located(const SourceFile& file, const x3::position_tagged& node);
// The element type of `name`; a vector type (`real[3]`) is refused unless `vector_allowed`
// (inputs, outputs and signals: `what` names the others in the message).
std::optional<ir::Type> parse_type(const SourceFile& file, const ast::TypeName& name,
                                   Diagnostics& diagnostics, const char* what = nullptr);

class PlantBinding;  // lower_plant.hpp
// Whether a value of type `from` may stand where `to` is declared: bool and int count as reals,
// bool as an int; a real never silently becomes an int or a bool, nor an int a bool.
bool converts_implicitly(ir::Type from, ir::Type to);
// "'name' is int, but this is real; ..." with the explicit conversion to write instead.
std::string conversion_message(const std::string& name, ir::Type to, ir::Type from);
// Peels the one-operand wrappers that each precedence level of the grammar adds: the operand an
// expression of one operand is, or nullptr.
const ast::Operand* innermost(const ast::Expression& e);

struct PendingDefinition {
  const ast::Expression* value;
  SourceLocation location;  // the equation
  int element = -1;         // >= 0: the signal is element `element` of a vector defined by value
};

class Scope {
 public:
  Scope(const SourceFile& file, ir::Module& module, Diagnostics& diagnostics)
      : file_(file), module_(module), diagnostics_(diagnostics) {}
  // Constants are lowered with a scope of their own (an empty module).

  // Signals declared without a type: they take their definition's type.
  std::set<int> untyped;
  // The equation of each defined signal, lowered on demand by define().
  std::map<int, PendingDefinition> definitions;
  PlantBinding* plant = nullptr;         // the system's plant, once bound
  const ir::Program* program = nullptr;  // for file-level constants
  // Blocks with named members (state machines, FOX units): `hop.x` reads the signal "hop.x".
  std::set<std::string, std::less<>> member_blocks;
  // Instances whose module is unknown and a plant whose model did not load (each reported once,
  // where it is declared): what reads or drives them is not reported again.
  std::set<std::string, std::less<>> unresolved;
  // A machine's `signal` members ("hop.count"): readable only inside that machine, where
  // `local_names` maps their bare names while the machine is lowered (`active_machine`).
  std::set<std::string, std::less<>> private_members;
  std::map<std::string, int, std::less<>> local_names;
  std::string active_machine;
  // The element being lowered (>= 0) while a vector's definition is lowered once per element:
  // a vector name then means that element, a vector literal that item (docs/language.md).
  int element = -1;

  // Sets a signal's definition directly (blocks built from several pieces, like machines).
  void set_definition(int signal, ir::ExprPtr value, SourceLocation where);

  // Lowers the pending definition of a signal (once).
  void define(int signal);
  // An expression over signals; `target` is the signal it defines, or -1.
  ir::ExprPtr lower_signal_expression(const ast::Expression& e, int target);
  // An expression over constants and the module's first `parameter_limit` parameters.
  ir::ExprPtr lower_constant(const ast::Expression& e, int parameter_limit);

  int find_instance(std::string_view name) const;
  std::string suggest_signal(std::string_view name) const;

 private:
  friend class ExpressionLowering;
  friend class CallLowering;   // lower_call.cpp
  friend class SizeInference;  // lower_vector.cpp
  ir::Type signal_type(int signal);

  const SourceFile& file_;
  ir::Module& module_;
  Diagnostics& diagnostics_;
  bool check_size(int signal, const PendingDefinition& pending);

  std::set<int> in_progress_;
  std::set<int> provisional_reads_;      // untyped signals read inside their own definitions
  std::map<int, bool> vector_sizes_ok_;  // per vector (its first signal): its definition's size
  std::set<int> done_;
  std::map<int, int> derivative_signals_;  // continuous state -> its `x.der` signal
  int hidden_blocks_ = 0;
  mutable std::map<std::string, int, std::less<>> instance_index_;  // find_instance()
  mutable std::size_t instances_indexed_ = 0;
};

}  // namespace dyson::compiler::passes
