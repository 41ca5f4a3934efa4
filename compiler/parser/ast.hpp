// The DND syntax tree, exactly as written: produced by the X3 grammar, consumed only by
// `passes/lower`, which turns it into Dyson's IR at once, and by `graph/`, which draws it. Every
// node that can be named in a diagnostic derives from position_tagged; `id_first` holds the node's
// byte offset in its file, `id_last` the offset just past its text.
#pragma once

#include <boost/optional.hpp>
#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <string>
#include <vector>

namespace dyson::compiler::ast {

namespace x3 = boost::spirit::x3;

struct Identifier : x3::position_tagged {
  std::string name;
};

// a, a.b, a.b.c: a signal, an instance's port, a plant's joint sensor.
struct Path : x3::position_tagged {
  std::vector<Identifier> parts;
};

struct Number : x3::position_tagged {
  double value = 0;
  std::string unit;  // "", "s", "ms" or "Hz"
};

struct Boolean : x3::position_tagged {
  bool value = false;
};

struct StringLiteral : x3::position_tagged {
  std::string text;
};

// v[2], inst.y[0]: one element of a vector signal (the index is a whole-number literal).
struct Index : x3::position_tagged {
  Path target;
  unsigned index = 0;
};

struct Call;
struct Unary;
struct Conditional;
struct Expression;
struct VectorLiteral;

using Operand = x3::variant<Number, Boolean, x3::forward_ast<Call>, Index, Path,
                            x3::forward_ast<Unary>, x3::forward_ast<Conditional>,
                            x3::forward_ast<Expression>, x3::forward_ast<VectorLiteral>>;

// One `op operand` link of a left-associative chain at one precedence level.
struct Operation : x3::position_tagged {
  std::string op;
  Operand operand;
};

struct Expression : x3::position_tagged {
  Operand first;
  std::vector<Operation> rest;
};

struct Unary : x3::position_tagged {
  std::string op;  // "-", "+", "not"
  Operand operand;
};

struct Conditional : x3::position_tagged {
  Expression condition, if_true, if_false;
};

// [a, b, c]: a vector's items, or the breakpoints and values of lookup().
struct VectorLiteral : x3::position_tagged {
  std::vector<Expression> items;
};

// `name = value` or a positional `value`, in calls and instance connections.
struct Argument : x3::position_tagged {
  boost::optional<Identifier> name;
  Expression value;
};

struct Call : x3::position_tagged {
  Identifier function;
  std::vector<Argument> arguments;
};

// real, bool, int; with a size (real[3]) a fixed-size vector.
struct TypeName : x3::position_tagged {
  std::string name;
  unsigned size = 0;  // 0: a scalar
};

struct Parameter : x3::position_tagged {
  Identifier name;
  boost::optional<TypeName> type;
  boost::optional<Expression> default_value;
};

// input / output / signal declarations, optionally with their defining equation.
struct Declaration : x3::position_tagged {
  std::string kind;
  Identifier name;
  boost::optional<TypeName> type;
  boost::optional<Expression> value;
};

struct Equation : x3::position_tagged {
  Path target;
  boost::optional<unsigned> index;  // `v[1] = ...`: refused by lowering (define the whole vector)
  Expression value;
};

// instance NAME = MODULE(parameters)(inputs);  or  instance NAME = MODULE(inputs);
struct Instance : x3::position_tagged {
  Identifier name;
  Identifier module;
  std::vector<Argument> first;
  boost::optional<std::vector<Argument>> second;
};

struct PlantSetting : x3::position_tagged {
  Path target;
  Expression value;
};

// `, terrain = "course.json"` after the model file.
struct PlantOption : x3::position_tagged {
  Identifier name;
  StringLiteral value;
};

// plant NAME = urdf("file.urdf"[, terrain = "file.json"]) { joint.q0 = ...; }
struct Plant : x3::position_tagged {
  Identifier name;
  Identifier loader;
  StringLiteral path;
  std::vector<PlantOption> options;
  std::vector<PlantSetting> settings;
};

// -> target when condition;   or   -> target after duration;
struct Transition : x3::position_tagged {
  Identifier target;
  std::string kind;  // "when" or "after"
  Expression condition;
};

// entry { v = expression; ... }: assignments to machine variables when the state is entered.
struct EntryAction : x3::position_tagged {
  std::string kind;  // "entry"
  std::vector<Equation> assignments;
};

struct Machine;

// A state's contents: its transitions, entry action and equations, and machines nested in it
// (hierarchical machines: they run while the state is active).
using StateItem = x3::variant<Transition, EntryAction, Equation, x3::forward_ast<Machine>>;

struct MachineState : x3::position_tagged {
  Identifier name;
  std::vector<StateItem> items;
};

// machine NAME initial STATE { output ...; signal ...; state S { out = ...; -> T when c; } }
struct Machine : x3::position_tagged {
  Identifier name;
  Identifier initial;
  std::vector<Declaration> members;  // outputs, and signals local to the machine
  std::vector<MachineState> states;
};

// One input of a FOX unit: `value in [min, max] / resolution`.
struct FoxInput : x3::position_tagged {
  Expression value, min, max, resolution;
};

struct FoxInputs : x3::position_tagged {
  std::string kind;  // "inputs"
  std::vector<FoxInput> inputs;
};

// gate EXPR;  error EXPR;  hold EXPR;
struct FoxClause : x3::position_tagged {
  std::string kind;
  Expression value;
};

using FoxItem = x3::variant<FoxInputs, FoxClause>;

// fox NAME(settings) { inputs ...; gate ...; error ...; }
struct Fox : x3::position_tagged {
  Identifier name;
  std::vector<Argument> settings;
  std::vector<FoxItem> items;
};

using Statement = x3::variant<Declaration, Instance, Plant, Machine, Fox, Equation>;

struct Module : x3::position_tagged {
  std::string kind;  // "module" or "system"
  Identifier name;
  std::vector<Parameter> parameters;
  boost::optional<Number> rate;  // rate 100 Hz, rate 10 ms
  std::vector<Statement> body;
};

struct Import : x3::position_tagged {
  StringLiteral path;
};

// const NAME [: type] = value;  at file level, visible in every module.
struct Constant : x3::position_tagged {
  Identifier name;
  boost::optional<TypeName> type;
  Expression value;
};

using Item = x3::variant<Import, Constant, Module>;

struct File {
  std::vector<Item> items;
};

}  // namespace dyson::compiler::ast
