// Expressions of Dyson's IR: immutable nodes, built only through the factories below, which
// check the invariants (operand types, arity). A type error in user DND is diagnosed by the
// lowering pass before any factory is called; a factory that refuses is a bug in Dyson.
#pragma once

#include "compiler/source.hpp"

#include <memory>
#include <string_view>
#include <vector>

namespace dyson::compiler::ir {

// int values are whole numbers; generated code holds them in doubles, exact to 2^53.
enum class Type { real, boolean, integer };
std::string_view type_name(Type t);
// Arithmetic accepts all three; bool and int are counted as numbers where a real is expected.
inline bool is_whole(Type t) {
  return t == Type::boolean || t == Type::integer;
}

// What a reference names. Inside a module: its parameters, signals (inputs, outputs, locals),
// continuous states, the outputs of its instances, the plant's sensors, and time. After
// elaboration (passes/elaborate) only flat parameters, signals, states, sensors and time remain.
// `discrete` reads a discrete block's state (its value held since the last step boundary);
// `started` is false until the first step boundary, so that edges cannot fire at t = 0; with
// port kEdgeClock it is an edge's clock, which under a module's sample rate also needs the tick.
enum class RefKind { parameter, signal, state, discrete, instance_output, sensor, time, started };

// A plant sensor: a joint position coordinate (index into q), a velocity coordinate (into v), or
// a measured quantity (index into Plant::measurements).
enum class SensorQuantity { position, velocity, measured };

constexpr int kEdgeClock = 1;  // Ref::port of `started` in an edge

struct Ref {
  RefKind kind = RefKind::time;
  int index = 0;  // parameter/signal/state/instance index; q/v/measurement index for sensors
  int port = 0;   // instance_output: the module's signal index; sensor: SensorQuantity
};

enum class Op {
  negate,
  logical_not,  // unary
  add,
  subtract,
  multiply,
  divide,
  modulo,  // arithmetic
  power,
  equal,
  not_equal,
  less,
  less_equal,
  greater,
  greater_equal,  // comparison
  logical_and,
  logical_or
};

enum class Function {
  sin,
  cos,
  tan,
  asin,
  acos,
  atan,
  atan2,
  sinh,
  cosh,
  tanh,
  exp,
  log,
  log10,
  sqrt,
  abs,
  floor,
  ceil,
  min,
  max,
  pow,
  hypot,
  sgn,
  sign,
  clamp,
  to_int,  // int(x): x truncated towards zero, the one conversion from real to int
  wrap,    // an angle wrapped to (-pi, pi] (runtime/dnd_math.hpp)
  deg,     // radians to degrees
  rad      // degrees to radians
};

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

enum class ExprKind { constant, ref, unary, binary, select, call };

struct Expr {
  ExprKind kind;
  Type type;
  SourceLocation location;
  double value = 0;                   // constant (booleans: 0 or 1)
  Ref ref;                            // ref
  Op op = Op::add;                    // unary, binary
  Function function = Function::sin;  // call
  std::vector<ExprPtr> operands;      // unary: 1, binary: 2, select: condition, then, else

  Expr() = default;
  Expr(const Expr&) = default;
  Expr& operator=(const Expr&) = delete;
  // Releases the operands with a worklist, not recursively, so that a chain of a million terms
  // (a left-leaning tree a million levels deep) cannot overflow the stack when it is destroyed.
  ~Expr();
};

bool is_unary(Op op);
bool is_comparison(Op op);
bool is_logical(Op op);
std::string_view op_spelling(Op op);  // as written in DND

// --- Factories ---------------------------------------------------------------------------------
ExprPtr constant(double value, Type type, SourceLocation where);
ExprPtr reference(Ref ref, Type type, SourceLocation where);
// Arithmetic takes real, int or bool operands (bool counts as 0 or 1, as the thesis' tables write
// `(not s1) * e1`); + - * % and negation of ints (or an int and a bool) give int, / and ^ give
// real; logic takes bool operands; comparisons give bool.
ExprPtr unary(Op op, ExprPtr operand, SourceLocation where);
ExprPtr binary(Op op, ExprPtr lhs, ExprPtr rhs, SourceLocation where);
ExprPtr select(ExprPtr condition, ExprPtr if_true, ExprPtr if_false, SourceLocation where);
ExprPtr call(Function function, std::vector<ExprPtr> arguments, SourceLocation where);

// Rebuilds `e` with every reference replaced by `map(ref, node)` (which returns a new
// expression), calling `map` in left-to-right order; nodes without references below them are
// copied too. Elaboration uses it to move module-level expressions into the flat network.
// Iterative (an explicit stack), so that arbitrarily deep trees cannot overflow the stack.
template <typename Map>
ExprPtr substitute(const ExprPtr& e, const Map& map) {
  struct Pending {
    std::shared_ptr<Expr> copy;
    std::size_t next = 0;  // the operand to rebuild next
  };
  std::vector<Pending> stack;
  ExprPtr result;
  const ExprPtr* visit = &e;
  for (;;) {
    if (visit) {
      const ExprPtr& node = *visit;
      visit = nullptr;
      if (node->kind == ExprKind::ref) {
        result = map(node->ref, *node);
      } else if (node->operands.empty()) {
        result = node;
      } else {
        stack.push_back({std::make_shared<Expr>(*node), 0});
        visit = &stack.back().copy->operands[0];
        continue;
      }
    }
    if (stack.empty()) return result;
    Pending& top = stack.back();
    top.copy->operands[top.next++] = std::move(result);
    if (top.next < top.copy->operands.size()) {
      // The copy still holds the original operand here, which is what gets rebuilt.
      visit = &top.copy->operands[top.next];
      continue;
    }
    result = std::move(top.copy);
    stack.pop_back();
  }
}

// Calls `visit(ref)` for every reference in `e`, in left-to-right order. Iterative.
template <typename Visit>
void for_each_ref(const Expr& e, const Visit& visit) {
  std::vector<const Expr*> stack{&e};
  while (!stack.empty()) {
    const Expr* node = stack.back();
    stack.pop_back();
    if (node->kind == ExprKind::ref) visit(node->ref);
    for (auto o = node->operands.rbegin(); o != node->operands.rend(); ++o)
      stack.push_back(o->get());
  }
}

// The number of nodes in `e` (shared subtrees counted each time they are reached). Iterative.
inline std::size_t node_count(const Expr& e) {
  std::size_t count = 0;
  std::vector<const Expr*> stack{&e};
  while (!stack.empty()) {
    const Expr* node = stack.back();
    stack.pop_back();
    ++count;
    for (const auto& o : node->operands) stack.push_back(o.get());
  }
  return count;
}

}  // namespace dyson::compiler::ir
