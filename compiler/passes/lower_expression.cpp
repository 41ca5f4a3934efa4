#include "compiler/passes/lower_expression.hpp"

#include "compiler/passes/lower_plant.hpp"
#include "runtime/name_suggestions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

namespace dyson::compiler::passes {

using ir::ExprPtr;
using ir::Op;
using ir::RefKind;
using ir::SignalKind;
using ir::Type;

SourceLocation located(const SourceFile& file, const x3::position_tagged& node) {
  return file.location(static_cast<std::size_t>(std::max(node.id_first, 0)));
}

std::optional<Type> parse_type(const SourceFile& file, const ast::TypeName& name,
                               Diagnostics& diagnostics) {
  if (name.name == "real") return Type::real;
  if (name.name == "bool") return Type::boolean;
  if (name.name == "int") return Type::integer;
  diagnostics.error(located(file, name),
                    "unknown type '" + name.name + "'; expected real, bool or int");
  return std::nullopt;
}

bool converts_implicitly(Type from, Type to) {
  return from == to || to == Type::real || (to == Type::integer && from == Type::boolean);
}

std::string conversion_message(const std::string& name, Type to, Type from) {
  const std::string message = "'" + name + "' is " + std::string(ir::type_name(to)) +
                              ", but this is " + std::string(ir::type_name(from));
  if (to == Type::boolean) return message + "; compare it with a threshold, e.g. 'x > 0'";
  return message + "; convert it explicitly, e.g. 'int(floor(x))' (int() truncates)";
}

namespace {

struct BuiltinFunction {
  std::string_view name;
  ir::Function function;
  int arity;
};

constexpr BuiltinFunction kFunctions[] = {
    {"sin", ir::Function::sin, 1},     {"cos", ir::Function::cos, 1},
    {"tan", ir::Function::tan, 1},     {"asin", ir::Function::asin, 1},
    {"acos", ir::Function::acos, 1},   {"atan", ir::Function::atan, 1},
    {"atan2", ir::Function::atan2, 2}, {"sinh", ir::Function::sinh, 1},
    {"cosh", ir::Function::cosh, 1},   {"tanh", ir::Function::tanh, 1},
    {"exp", ir::Function::exp, 1},     {"log", ir::Function::log, 1},
    {"log10", ir::Function::log10, 1}, {"sqrt", ir::Function::sqrt, 1},
    {"abs", ir::Function::abs, 1},     {"floor", ir::Function::floor, 1},
    {"ceil", ir::Function::ceil, 1},   {"min", ir::Function::min, 2},
    {"max", ir::Function::max, 2},     {"pow", ir::Function::pow, 2},
    {"hypot", ir::Function::hypot, 2}, {"sgn", ir::Function::sgn, 1},
    {"sign", ir::Function::sign, 1},   {"clamp", ir::Function::clamp, 3},
    {"int", ir::Function::to_int, 1},
};

Op binary_op(const std::string& s) {
  static const std::map<std::string, Op, std::less<>> ops{
      {"+", Op::add},           {"-", Op::subtract},   {"*", Op::multiply},
      {"/", Op::divide},        {"%", Op::modulo},     {"^", Op::power},
      {"==", Op::equal},        {"!=", Op::not_equal}, {"<", Op::less},
      {"<=", Op::less_equal},   {">", Op::greater},    {">=", Op::greater_equal},
      {"and", Op::logical_and}, {"or", Op::logical_or}};
  return ops.at(s);
}

// Peels the one-operand wrappers that each precedence level of the grammar adds.
const ast::Operand* innermost(const ast::Expression& e) {
  const ast::Operand* o = &e.first;
  if (!e.rest.empty()) return nullptr;
  while (const auto* inner = boost::get<x3::forward_ast<ast::Expression>>(o)) {
    if (!inner->get().rest.empty()) return nullptr;
    o = &inner->get().first;
  }
  return o;
}

const x3::position_tagged& tagged(const ast::Operand& o) {
  return boost::apply_visitor(
      [](const auto& node) -> const x3::position_tagged& {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_base_of_v<x3::position_tagged, T>) {
          return node;
        } else {
          return node.get();
        }
      },
      o);
}

}  // namespace

// Lowers one expression. Returns nullptr after reporting an error; callers then skip the
// construct, so one mistake gives one message.
class ExpressionLowering {
 public:
  ExpressionLowering(Scope& scope, int target, int parameter_limit)
      : scope_(scope), target_(target), parameter_limit_(parameter_limit) {}

  ExprPtr expression(const ast::Expression& e) {
    ExprPtr lhs = operand(e.first);
    for (const auto& operation : e.rest) {
      ExprPtr rhs = operand(operation.operand);
      if (!lhs || !rhs) {
        lhs = nullptr;
        continue;
      }
      const Op op = binary_op(operation.op);
      if (ir::is_logical(op)) {
        if (!require_bool(*lhs, operation.op, tagged(e.first)) ||
            !require_bool(*rhs, operation.op, tagged(operation.operand))) {
          lhs = nullptr;
          continue;
        }
      }
      lhs = ir::binary(op, lhs, rhs, at(operation));
    }
    return lhs;
  }

  // The definition of the target signal: `x = integrate(...)` makes x the state itself.
  ExprPtr definition(const ast::Expression& e) {
    if (const ast::Operand* o = innermost(e)) {
      if (const auto* c = boost::get<x3::forward_ast<ast::Call>>(o)) {
        if (const auto* b = find_block(c->get().function.name)) return block(c->get(), *b, target_);
      }
    }
    return expression(e);
  }

 private:
  SourceLocation at(const x3::position_tagged& node) const { return located(scope_.file_, node); }
  Diagnostics& diagnostics() { return scope_.diagnostics_; }
  bool constant_mode() const { return parameter_limit_ >= 0; }

  bool require_bool(const ir::Expr& e, const std::string& op, const x3::position_tagged& where) {
    if (e.type == Type::boolean) return true;
    diagnostics().error(at(where), "'" + op + "' needs bool operands, but this is " +
                                       std::string(ir::type_name(e.type)));
    return false;
  }

  ExprPtr operand(const ast::Operand& o) {
    return boost::apply_visitor([this](const auto& node) { return this->node(node); }, o);
  }

  // A literal without a unit whose value is whole is an int (`3`, `2.0`); it counts as a real
  // wherever a real is expected.
  ExprPtr node(const ast::Number& n) {
    const bool whole = n.unit.empty() && n.value == std::trunc(n.value) && n.value < 9.007e15;
    return ir::constant(n.unit == "ms" ? n.value * 1e-3 : n.value,
                        whole ? Type::integer : Type::real, at(n));
  }
  ExprPtr node(const ast::Boolean& b) {
    return ir::constant(b.value ? 1.0 : 0.0, Type::boolean, at(b));
  }
  ExprPtr node(const x3::forward_ast<ast::Expression>& e) { return expression(e.get()); }

  ExprPtr node(const x3::forward_ast<ast::VectorLiteral>& v) {
    diagnostics().error(at(v.get()),
                        "a vector can only be an argument of lookup() so far "
                        "(vector signals are designed: docs/language.md)");
    return nullptr;
  }

  ExprPtr node(const x3::forward_ast<ast::Unary>& u_ast) {
    const ast::Unary& u = u_ast.get();
    ExprPtr operand_value = operand(u.operand);
    if (!operand_value) return nullptr;
    if (u.op == "+") return operand_value;
    if (u.op == "not") {
      if (!require_bool(*operand_value, "not", tagged(u.operand))) return nullptr;
      return ir::unary(Op::logical_not, operand_value, at(u));
    }
    return ir::unary(Op::negate, operand_value, at(u));
  }

  ExprPtr node(const x3::forward_ast<ast::Conditional>& c_ast) {
    const ast::Conditional& c = c_ast.get();
    ExprPtr condition = expression(c.condition);
    ExprPtr if_true = expression(c.if_true);
    ExprPtr if_false = expression(c.if_false);
    if (!condition || !if_true || !if_false) return nullptr;
    if (condition->type != Type::boolean) {
      diagnostics().error(at(c.condition), "the condition of 'if' must be bool, but this is real");
      return nullptr;
    }
    return ir::select(condition, if_true, if_false, at(c));
  }

  ExprPtr node(const x3::forward_ast<ast::Call>& c_ast) {
    const ast::Call& c = c_ast.get();
    const std::string& name = c.function.name;
    if (name == "der") return derivative(c);
    if (name == "lookup") return lookup(c);
    if (const auto* b = find_block(name)) return block(c, *b, -1);
    const auto* builtin = find_function(name);
    if (!builtin) {
      std::vector<std::string_view> names{"integrate", "der",     "lookup", "pre",
                                          "rising",    "falling", "edge",   "hold",
                                          "since",     "pulse",   "gate"};
      for (const auto& f : kFunctions) names.push_back(f.name);
      diagnostics().error(at(c.function),
                          "unknown function '" + name + "'" + runtime::did_you_mean(name, names));
      return nullptr;
    }
    if (static_cast<int>(c.arguments.size()) != builtin->arity) {
      diagnostics().error(at(c.function), name + "() takes " + std::to_string(builtin->arity) +
                                              " argument" + (builtin->arity == 1 ? "" : "s") +
                                              ", but " + std::to_string(c.arguments.size()) +
                                              " are given");
      return nullptr;
    }
    std::vector<ExprPtr> args;
    for (const auto& a : c.arguments) {
      if (a.name) {
        diagnostics().error(at(*a.name), name + "() takes no named arguments");
        return nullptr;
      }
      args.push_back(expression(a.value));
      if (!args.back()) return nullptr;
    }
    return ir::call(builtin->function, std::move(args), at(c.function));
  }

  static const BuiltinFunction* find_function(std::string_view name) {
    for (const auto& f : kFunctions) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }

  // --- Blocks: calls that own state -------------------------------------------------------

  struct BlockSignature {
    std::string_view name;
    std::vector<std::string_view> arguments;  // in positional order
    std::size_t required;                     // the first `required` must be given
    std::string_view usage;
  };

  static const BlockSignature* find_block(std::string_view name) {
    static const std::vector<BlockSignature> blocks{
        {"integrate",
         {"input", "init", "min", "max"},
         1,
         "integrate(u, init = 0, min = .., max = ..)"},
        {"pre", {"input", "init"}, 1, "pre(x, init = 0)"},
        {"rising", {"input"}, 1, "rising(condition)"},
        {"falling", {"input"}, 1, "falling(condition)"},
        {"edge", {"input"}, 1, "edge(condition)"},
        {"hold", {"input", "when", "init"}, 2, "hold(x, when = event, init = 0)"},
        {"since", {"input"}, 1, "since(event)"},
        {"pulse", {"input", "duration"}, 2, "pulse(event, duration)"},
        {"gate", {"input", "when"}, 2, "gate(x, when = condition)"},
    };
    for (const auto& b : blocks) {
      if (b.name == name) return &b;
    }
    return nullptr;
  }

  // Matches a call's arguments (positional, then named) to a block's signature.
  std::optional<std::vector<const ast::Expression*>> bind(const ast::Call& c,
                                                          const BlockSignature& block) {
    std::vector<const ast::Expression*> bound(block.arguments.size(), nullptr);
    const std::string name(block.name);
    for (std::size_t i = 0; i < c.arguments.size(); ++i) {
      const auto& a = c.arguments[i];
      std::size_t slot = i;
      if (a.name) {
        const auto it = std::find(block.arguments.begin(), block.arguments.end(), a.name->name);
        if (it == block.arguments.end()) {
          diagnostics().error(at(*a.name), name + "() has no argument '" + a.name->name +
                                               "'; it is " + std::string(block.usage));
          return std::nullopt;
        }
        slot = static_cast<std::size_t>(it - block.arguments.begin());
      } else if (i >= block.arguments.size()) {
        diagnostics().error(at(a), "too many arguments: " + std::string(block.usage));
        return std::nullopt;
      }
      if (bound[slot]) {
        diagnostics().error(at(a), name + "() argument '" + std::string(block.arguments[slot]) +
                                       "' is given twice");
        return std::nullopt;
      }
      bound[slot] = &a.value;
    }
    for (std::size_t i = 0; i < block.required; ++i) {
      if (!bound[i]) {
        diagnostics().error(at(c.function), name + "() needs its '" +
                                                std::string(block.arguments[i]) +
                                                "': " + std::string(block.usage));
        return std::nullopt;
      }
    }
    return bound;
  }

  ExprPtr block(const ast::Call& c, const BlockSignature& signature, int signal) {
    const std::string name(signature.name);
    if (constant_mode()) {
      diagnostics().error(at(c.function), name +
                                              "() is a block, not a constant: it cannot "
                                              "appear in a parameter value");
      return nullptr;
    }
    auto args = bind(c, signature);
    if (!args) return nullptr;
    const SourceLocation where = at(c);
    const int all_parameters = static_cast<int>(scope_.module_.parameters.size());
    auto constant_or = [&](std::size_t i, ExprPtr fallback) -> ExprPtr {
      return (*args)[i] ? scope_.lower_constant(*(*args)[i], all_parameters) : fallback;
    };
    auto boolean = [&](std::size_t i) -> ExprPtr {
      ExprPtr e = expression(*(*args)[i]);
      if (e && e->type != Type::boolean) {
        diagnostics().error(located(scope_.file_, *(*args)[i]),
                            name + "() needs a bool '" + std::string(signature.arguments[i]) +
                                "', but this is real; compare it, e.g. 'x > 0'");
        return nullptr;
      }
      return e;
    };
    const auto zero = ir::constant(0.0, Type::real, where);
    const auto time = ir::reference({RefKind::time, 0, 0}, Type::real, where);

    if (name == "integrate") {
      ExprPtr input = expression(*(*args)[0]);
      ExprPtr initial = constant_or(1, zero);
      ExprPtr lower = (*args)[2] ? constant_or(2, nullptr) : nullptr;
      ExprPtr upper = (*args)[3] ? constant_or(3, nullptr) : nullptr;
      if (!input || !initial || ((*args)[2] && !lower) || ((*args)[3] && !upper)) return nullptr;
      return integrate(input, initial, lower, upper, signal, where);
    }
    if (name == "gate") {
      ExprPtr input = expression(*(*args)[0]);
      ExprPtr when = boolean(1);
      if (!input || !when) return nullptr;
      const auto off = input->type == Type::boolean ? ir::constant(0, Type::boolean, where) : zero;
      return ir::select(when, input, off, where);
    }
    if (name == "pre") {
      ExprPtr input = expression(*(*args)[0]);
      if (!input) return nullptr;
      ExprPtr initial = constant_or(1, ir::constant(0.0, input->type, where));
      if (!initial) return nullptr;
      return discrete(name, input->type, initial, input, nullptr, signal, where);
    }
    if (name == "rising" || name == "falling" || name == "edge") {
      // The previous value of the condition; an edge needs two instants, so none at t = 0.
      ExprPtr now = boolean(0);
      if (!now) return nullptr;
      ExprPtr before = discrete(name, Type::boolean, ir::constant(0, Type::boolean, where), now,
                                nullptr, -1, where);
      ExprPtr change =
          name == "rising"
              ? ir::binary(Op::logical_and, now, ir::unary(Op::logical_not, before, where), where)
          : name == "falling"
              ? ir::binary(Op::logical_and, ir::unary(Op::logical_not, now, where), before, where)
              : ir::binary(Op::not_equal, now, before, where);
      const auto clock = ir::reference({RefKind::started, 0, ir::kEdgeClock}, Type::boolean, where);
      return ir::binary(Op::logical_and, clock, change, where);
    }
    if (name == "hold") {
      ExprPtr input = expression(*(*args)[0]);
      ExprPtr when = boolean(1);
      if (!input || !when) return nullptr;
      ExprPtr initial = constant_or(2, ir::constant(0.0, input->type, where));
      if (!initial) return nullptr;
      return discrete(name, input->type, initial, input, when, signal, where);
    }
    if (name == "since") {
      // The time of the last event (the start until there is one).
      ExprPtr when = boolean(0);
      if (!when) return nullptr;
      ExprPtr last = discrete(name, Type::real, zero, time, when, -1, where);
      return ir::binary(Op::subtract, time, last, where);
    }
    // pulse(event, duration): true for `duration` after each event.
    ExprPtr when = boolean(0);
    ExprPtr duration = constant_or(1, nullptr);
    if (!when || !duration) return nullptr;
    ExprPtr last =
        discrete(name, Type::real, ir::unary(Op::negate, duration, where), time, when, -1, where);
    return ir::binary(Op::less, ir::binary(Op::subtract, time, last, where), duration, where);
  }

  // der(x): the derivative of a signal that is a continuous state (`x = integrate(u, ...)`), as
  // the solver sees it (0 where a limit holds the state). The derivative gets a signal of its
  // own, `x.der`, which the state's derivative and every der(x) read.
  ExprPtr derivative(const ast::Call& c) {
    if (constant_mode()) {
      diagnostics().error(at(c.function),
                          "der() changes during a run: it cannot appear in a "
                          "parameter value");
      return nullptr;
    }
    const ast::Operand* o =
        c.arguments.size() == 1 && !c.arguments[0].name ? innermost(c.arguments[0].value) : nullptr;
    const auto* path = o ? boost::get<ast::Path>(o) : nullptr;
    if (!path || path->parts.size() != 1) {
      diagnostics().error(at(c), "der() takes one name: der(x), where x is a signal of " +
                                     scope_.module_.name + " defined by integrate(...)");
      return nullptr;
    }
    const std::string& x = path->parts[0].name;
    ir::Module& m = scope_.module_;
    const int signal = m.find_signal(x);
    const auto pending = scope_.definitions.find(signal);
    const ast::Operand* definition =
        pending != scope_.definitions.end() ? innermost(*pending->second.value) : nullptr;
    const auto* call = definition ? boost::get<x3::forward_ast<ast::Call>>(definition) : nullptr;
    if (!call || call->get().function.name != "integrate") {
      diagnostics().error(at(*path), "'" + x +
                                         "' is not a continuous state: der() needs a signal "
                                         "defined by integrate(...), e.g. 'signal " +
                                         x + ": real = integrate(u);'");
      if (pending != scope_.definitions.end()) {
        diagnostics().note(pending->second.location, "'" + x + "' is defined here");
      }
      return nullptr;
    }
    if (scope_.in_progress_.count(signal)) {
      diagnostics().error(at(c), "der(" + x + ") inside the definition of " + x +
                                     " itself: a derivative cannot depend on itself");
      return nullptr;
    }
    scope_.define(signal);
    const ExprPtr& value = m.signals[static_cast<std::size_t>(signal)].definition;
    if (!value || value->kind != ir::ExprKind::ref || value->ref.kind != RefKind::state) {
      return nullptr;  // its definition had an error, already reported
    }
    const int state = value->ref.index;
    auto [it, inserted] = scope_.derivative_signals_.emplace(state, -1);
    if (inserted) {
      ir::State& s = m.states[static_cast<std::size_t>(state)];
      const ExprPtr rate = hidden_signal(x + ".der", s.derivative);
      s.derivative = rate;
      it->second = rate->ref.index;
    }
    return ir::reference({RefKind::signal, it->second, 0}, Type::real, at(c));
  }

  // The value of a constant expression of numbers (no parameters), or nullopt.
  static std::optional<double> fold(const ir::Expr& e) {
    if (e.kind == ir::ExprKind::constant) return e.value;
    if (e.kind == ir::ExprKind::unary && e.op == Op::negate) {
      if (auto v = fold(*e.operands[0])) return -*v;
    }
    if (e.kind == ir::ExprKind::binary) {
      const auto a = fold(*e.operands[0]), b = fold(*e.operands[1]);
      if (!a || !b) return std::nullopt;
      switch (e.op) {
        case Op::add: return *a + *b;
        case Op::subtract: return *a - *b;
        case Op::multiply: return *a * *b;
        case Op::divide: return *a / *b;
        default: return std::nullopt;
      }
    }
    return std::nullopt;
  }

  // lookup(x, [x0, x1, ...], [y0, y1, ...]): piecewise-linear interpolation over breakpoints
  // (numbers, strictly increasing, checked here), clamped to y0 below x0 and to the last value
  // above the last breakpoint. The values may use parameters. Lowered to a chain of selects.
  ExprPtr lookup(const ast::Call& c) {
    const std::string usage = "lookup(x, [x0, x1, ...], [y0, y1, ...])";
    if (c.arguments.size() != 3 || c.arguments[0].name || c.arguments[1].name ||
        c.arguments[2].name) {
      diagnostics().error(at(c.function), "lookup() takes three arguments: " + usage);
      return nullptr;
    }
    auto vector = [&](const ast::Argument& a) -> const ast::VectorLiteral* {
      const ast::Operand* o = innermost(a.value);
      const auto* v = o ? boost::get<x3::forward_ast<ast::VectorLiteral>>(o) : nullptr;
      if (!v) diagnostics().error(at(a), "lookup() needs a vector here ('[0, 1, 2]'): " + usage);
      return v ? &v->get() : nullptr;
    };
    const ast::VectorLiteral* xs = vector(c.arguments[1]);
    const ast::VectorLiteral* ys = vector(c.arguments[2]);
    if (!xs || !ys) return nullptr;
    if (xs->items.size() != ys->items.size() || xs->items.size() < 2) {
      diagnostics().error(at(*ys),
                          "lookup() needs as many values as breakpoints, at least two, "
                          "but there are " +
                              std::to_string(xs->items.size()) + " breakpoints and " +
                              std::to_string(ys->items.size()) + " values");
      return nullptr;
    }
    ExprPtr x = expression(c.arguments[0].value);
    if (!x) return nullptr;
    if (x->type == Type::boolean) {
      diagnostics().error(at(c.arguments[0]), "lookup() needs a number to look up, not a bool");
      return nullptr;
    }
    const SourceLocation where = at(c);
    const int all_parameters = static_cast<int>(scope_.module_.parameters.size());
    std::vector<double> breakpoints;
    std::vector<ExprPtr> values;
    for (std::size_t i = 0; i < xs->items.size(); ++i) {
      ExprPtr bx = scope_.lower_constant(xs->items[i], 0);
      ExprPtr by = scope_.lower_constant(ys->items[i], all_parameters);
      if (!bx || !by) return nullptr;
      const auto value = fold(*bx);
      if (!value) {
        diagnostics().error(located(scope_.file_, xs->items[i]),
                            "a lookup() breakpoint must be a number (constants allowed)");
        return nullptr;
      }
      if (!breakpoints.empty() && !(*value > breakpoints.back())) {
        diagnostics().error(located(scope_.file_, xs->items[i]),
                            "lookup() breakpoints must increase strictly, but " +
                                cpp_number(*value) + " follows " + cpp_number(breakpoints.back()));
        return nullptr;
      }
      if (by->type == Type::boolean) {
        diagnostics().error(located(scope_.file_, ys->items[i]),
                            "a lookup() value must be a number, not a bool");
        return nullptr;
      }
      breakpoints.push_back(*value);
      values.push_back(by);
    }
    // x is read once per segment: give an expression a signal of its own.
    if (x->kind != ir::ExprKind::ref) x = hidden_signal(state_name("lookup", -1), x);
    auto number = [&](double v) { return ir::constant(v, Type::real, where); };
    const std::size_t n = breakpoints.size();
    ExprPtr result = values[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) {
      // y_i + (x - x_i) * slope_i, the slope folded when the values are numbers.
      const auto y0 = fold(*values[i]), y1 = fold(*values[i + 1]);
      const double dx = breakpoints[i + 1] - breakpoints[i];
      ExprPtr slope =
          y0 && y1
              ? number((*y1 - *y0) / dx)
              : ir::binary(Op::divide, ir::binary(Op::subtract, values[i + 1], values[i], where),
                           number(dx), where);
      // Written as it reads: `x + 1.0` for x - (-1), no `0.0 +`, no `(x - 0.0)`, no `* 0.0`.
      const double x0 = breakpoints[i];
      ExprPtr offset =
          x0 == 0 ? x
                  : ir::binary(x0 < 0 ? Op::add : Op::subtract, x, number(std::fabs(x0)), where);
      ExprPtr segment = ir::binary(Op::multiply, offset, slope, where);
      if (!y0 || *y0 != 0) segment = ir::binary(Op::add, values[i], segment, where);
      if (y0 && y1 && *y0 == *y1) segment = values[i];
      result = ir::select(ir::binary(Op::less_equal, x, number(breakpoints[i + 1]), where), segment,
                          result, where);
    }
    return ir::select(ir::binary(Op::less_equal, x, number(breakpoints[0]), where), values[0],
                      result, where);
  }

  static std::string cpp_number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  }

  // A name for a block's state: the signal it defines, or `signal.blockN`.
  std::string state_name(std::string_view block, int signal) {
    ir::Module& m = scope_.module_;
    if (signal >= 0) return m.signals[static_cast<std::size_t>(signal)].name;
    const std::string owner =
        target_ >= 0 ? m.signals[static_cast<std::size_t>(target_)].name + "." : "";
    return owner + std::string(block) + std::to_string(++scope_.hidden_blocks_);
  }

  // A hidden signal that holds a block's output, so the block reads like a signal everywhere.
  ExprPtr hidden_signal(const std::string& name, ExprPtr value) {
    ir::Module& m = scope_.module_;
    ir::Signal hidden;
    hidden.name = name;
    hidden.kind = SignalKind::local;
    hidden.type = value->type;
    hidden.definition = value;
    hidden.location = hidden.definition_location = value->location;
    const int index = static_cast<int>(m.signals.size());
    m.signals.push_back(std::move(hidden));
    scope_.done_.insert(index);
    return ir::reference({RefKind::signal, index, 0}, value->type, value->location);
  }

  // integrate(u, init, min, max): a continuous state with derivative u. As the whole definition
  // of a signal it is that signal; elsewhere it gets a hidden signal of its own.
  ExprPtr integrate(ExprPtr derivative, ExprPtr initial, ExprPtr lower, ExprPtr upper, int signal,
                    SourceLocation where) {
    ir::Module& m = scope_.module_;
    const std::string name = state_name("integral", signal);
    const int state = static_cast<int>(m.states.size());
    m.states.push_back({name, derivative, initial, lower, upper, where});
    ExprPtr value = ir::reference({RefKind::state, state, 0}, Type::real, where);
    ExprPtr output = signal >= 0 ? ir::reference({RefKind::signal, signal, 0}, Type::real, where)
                                 : hidden_signal(name, value);
    if (lower || upper) {
      // At a limit the state stops: no derivative that would push it further out.
      ExprPtr out_low =
          lower ? ir::binary(
                      Op::logical_and, ir::binary(Op::less_equal, output, lower, where),
                      ir::binary(Op::less, derivative, ir::constant(0, Type::real, where), where),
                      where)
                : nullptr;
      ExprPtr out_high =
          upper ? ir::binary(Op::logical_and, ir::binary(Op::greater_equal, output, upper, where),
                             ir::binary(Op::greater, derivative, ir::constant(0, Type::real, where),
                                        where),
                             where)
                : nullptr;
      ExprPtr stop = out_low && out_high ? ir::binary(Op::logical_or, out_low, out_high, where)
                                         : (out_low ? out_low : out_high);
      m.states[static_cast<std::size_t>(state)].derivative =
          ir::select(stop, ir::constant(0, Type::real, where), derivative, where);
    }
    return signal >= 0 ? value : output;
  }

  ExprPtr discrete(std::string_view block, Type type, ExprPtr initial, ExprPtr next, ExprPtr when,
                   int signal, SourceLocation where) {
    ir::Module& m = scope_.module_;
    // A block that is a signal's whole definition shares its name; its state is `name.state`.
    const std::string name = state_name(block, signal) + (signal >= 0 ? ".state" : "");
    const int index = static_cast<int>(m.discrete_states.size());
    m.discrete_states.push_back({name, type, initial, next, when, where});
    return ir::reference({RefKind::discrete, index, 0}, type, where);
  }

  ExprPtr node(const ast::Path& p) {
    const SourceLocation where = at(p);
    const std::string& head = p.parts[0].name;
    ir::Module& m = scope_.module_;
    if (p.parts.size() == 1) {
      if (head == "pi") return ir::constant(std::numbers::pi, Type::real, where);
      if (const auto local = scope_.local_names.find(head); local != scope_.local_names.end()) {
        if (constant_mode()) return not_constant(where, head);
        return ir::reference({RefKind::signal, local->second, 0}, scope_.signal_type(local->second),
                             where);
      }
      if (head == "time") {
        if (constant_mode()) return not_constant(where, "time");
        return ir::reference({RefKind::time, 0, 0}, Type::real, where);
      }
      if (const int i = m.find_parameter(head); i >= 0) {
        if (constant_mode() && i >= parameter_limit_) {
          diagnostics().error(where,
                              "a parameter's default may use only the parameters before "
                              "it, and '" +
                                  head + "' comes later");
          return nullptr;
        }
        return ir::reference({RefKind::parameter, i, 0},
                             m.parameters[static_cast<std::size_t>(i)].type, where);
      }
      if (const int i = m.find_signal(head); i >= 0) {
        if (constant_mode()) return not_constant(where, head);
        return ir::reference({RefKind::signal, i, 0}, scope_.signal_type(i), where);
      }
      if (scope_.program) {
        if (const ir::Constant* c = scope_.program->find_constant(head)) {
          // A constant is its (constant) value, inlined where it is used.
          return ir::substitute(c->value, [](const ir::Ref&, const ir::Expr& e) {
            return std::make_shared<ir::Expr>(e);
          });
        }
      }
      if (scope_.find_instance(head) >= 0) {
        diagnostics().error(
            where,
            "'" + head + "' is an instance; read one of its outputs, e.g. '" + head + ".<output>'");
        return nullptr;
      }
      if (m.plant && head == m.plant->name) {
        diagnostics().error(where, "'" + head + "' is the plant; read a sensor, e.g. '" + head +
                                       ".<joint>.pos' or '" + head + ".<link>.z'");
        return nullptr;
      }
      diagnostics().error(where, "unknown name '" + head + "'" + scope_.suggest_signal(head));
      return nullptr;
    }
    if (scope_.member_blocks.count(head)) {
      if (constant_mode()) return not_constant(where, head + "." + p.parts[1].name);
      const std::string member = head + "." + p.parts[1].name;
      if (scope_.private_members.count(member) && scope_.active_machine != head) {
        diagnostics().error(at(p.parts[1]), "'" + p.parts[1].name +
                                                "' is a signal local to machine " + head +
                                                "; declare it 'output' to read it outside");
        return nullptr;
      }
      const int s = p.parts.size() == 2 ? m.find_signal(member) : -1;
      if (s < 0) {
        std::vector<std::string_view> members;
        for (const auto& sig : m.signals) {
          if (sig.name.rfind(head + ".", 0) == 0 && sig.name.find(".next") == std::string::npos) {
            members.push_back(std::string_view(sig.name).substr(head.size() + 1));
          }
        }
        diagnostics().error(at(p.parts[1]), "'" + head + "' has no output or state '" +
                                                p.parts[1].name + "'" +
                                                runtime::did_you_mean(p.parts[1].name, members));
        return nullptr;
      }
      return ir::reference({RefKind::signal, s, 0}, scope_.signal_type(s), where);
    }
    if (const int inst = scope_.find_instance(head); inst >= 0) {
      if (constant_mode()) return not_constant(where, head + "." + p.parts[1].name);
      const ir::Instance& instance = m.instances[static_cast<std::size_t>(inst)];
      const ir::Module& target = *instance.module;
      const std::string& port = p.parts[1].name;
      const int s = target.find_signal(port);
      if (p.parts.size() != 2 || s < 0 ||
          target.signals[static_cast<std::size_t>(s)].kind != SignalKind::output) {
        std::vector<std::string_view> outputs;
        for (const auto& sig : target.signals) {
          if (sig.kind == SignalKind::output) outputs.push_back(sig.name);
        }
        const bool is_input =
            s >= 0 && target.signals[static_cast<std::size_t>(s)].kind == SignalKind::input;
        diagnostics().error(at(p.parts[1]), is_input
                                                ? "'" + port + "' is an input of " + head + " (" +
                                                      target.name + "); only outputs can be read"
                                                : target.name + " has no output '" + port + "'" +
                                                      runtime::did_you_mean(port, outputs));
        return nullptr;
      }
      return ir::reference({RefKind::instance_output, inst, s},
                           target.signals[static_cast<std::size_t>(s)].type, where);
    }
    if (m.plant && head == m.plant->name) {
      if (constant_mode()) return not_constant(where, head + "." + p.parts[1].name);
      return scope_.plant->read(p, where);
    }
    diagnostics().error(where, "unknown name '" + head + "'" + scope_.suggest_signal(head));
    return nullptr;
  }

  ExprPtr not_constant(SourceLocation where, const std::string& name) {
    diagnostics().error(
        where, "a parameter value must be constant, but '" + name + "' changes during a run");
    return nullptr;
  }

  Scope& scope_;
  int target_;
  int parameter_limit_;  // >= 0: constant mode
};

void Scope::set_definition(int signal, ExprPtr value, SourceLocation where) {
  ir::Signal& s = module_.signals[static_cast<std::size_t>(signal)];
  s.definition = std::move(value);
  s.definition_location = where;
  done_.insert(signal);
}

void Scope::define(int signal) {
  if (done_.count(signal) || in_progress_.count(signal)) return;
  const auto it = definitions.find(signal);
  if (it == definitions.end()) return;
  in_progress_.insert(signal);
  // A module signal's definition does not see the locals of a machine being lowered.
  auto locals = std::exchange(local_names, {});
  auto machine = std::exchange(active_machine, {});
  ExpressionLowering lowering(*this, signal, -1);
  ExprPtr value = lowering.definition(*it->second.value);
  local_names = std::move(locals);
  active_machine = std::move(machine);
  in_progress_.erase(signal);
  done_.insert(signal);
  if (!value) return;
  ir::Signal& s = module_.signals[static_cast<std::size_t>(signal)];
  if (untyped.count(signal)) {
    s.type = value->type;
  } else if (s.type == Type::boolean && value->type != Type::boolean) {
    diagnostics_.error(it->second.location, "'" + s.name + "' is bool, but its definition is " +
                                                std::string(ir::type_name(value->type)) +
                                                "; compare it with a threshold, e.g. 'x > 0'");
    return;
  } else if (!converts_implicitly(value->type, s.type)) {
    diagnostics_.error(it->second.location, "'" + s.name + "' is int, but its definition is " +
                                                std::string(ir::type_name(value->type)) +
                                                "; convert it explicitly, e.g. 'int(floor(x))' "
                                                "(int() truncates)");
    return;
  }
  s.definition = value;
  s.definition_location = it->second.location;
}

Type Scope::signal_type(int signal) {
  // An untyped signal's type comes from its definition; inside a cycle of untyped signals the
  // provisional real stands (the cycle itself is reported by passes/schedule).
  if (untyped.count(signal)) define(signal);
  return module_.signals[static_cast<std::size_t>(signal)].type;
}

ExprPtr Scope::lower_signal_expression(const ast::Expression& e, int target) {
  ExpressionLowering lowering(*this, target, -1);
  return lowering.expression(e);
}

ExprPtr Scope::lower_constant(const ast::Expression& e, int parameter_limit) {
  ExpressionLowering lowering(*this, -1, parameter_limit);
  return lowering.expression(e);
}

int Scope::find_instance(std::string_view name) const {
  for (std::size_t i = 0; i < module_.instances.size(); ++i) {
    if (module_.instances[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string Scope::suggest_signal(std::string_view name) const {
  std::vector<std::string_view> names;
  for (const auto& s : module_.signals) names.push_back(s.name);
  for (const auto& p : module_.parameters) names.push_back(p.name);
  for (const auto& i : module_.instances) names.push_back(i.name);
  return runtime::did_you_mean(name, names);
}

}  // namespace dyson::compiler::passes
