#include "compiler/passes/lower_call.hpp"

#include "compiler/passes/lower_vector.hpp"
#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dyson::compiler::passes {

using ir::ExprPtr;
using ir::Op;
using ir::RefKind;
using ir::SignalKind;
using ir::Type;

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
    {"int", ir::Function::to_int, 1},  {"wrap", ir::Function::wrap, 1},
    {"deg", ir::Function::deg, 1},     {"rad", ir::Function::rad, 1},
};

}  // namespace

// Lowers one call. Returns nullptr after reporting an error; callers then skip the construct, so
// one mistake gives one message.
class CallLowering {
 public:
  CallLowering(Scope& scope, int target, int parameter_limit)
      : scope_(scope), target_(target), parameter_limit_(parameter_limit) {}

  ExprPtr call(const ast::Call& c) {
    const std::string& name = c.function.name;
    if (name == "der") return derivative(c);
    if (name == "lookup") return lookup(c);
    if (name == "sum" || name == "dot" || name == "norm") return reduction(c);
    if (const auto* b = find_block(name)) return block(c, *b, -1);
    const auto* builtin = find_function(name);
    if (!builtin && scope_.program && scope_.program->find(name)) {
      diagnostics().error(at(c.function), "'" + name +
                                              "' is a module, not a function: instantiate it, "
                                              "'instance m = " +
                                              name + "(...);', and read its outputs as 'm.y'");
      return nullptr;
    }
    if (!builtin) {
      std::vector<std::string_view> names{"integrate", "der",  "lookup", "pre",   "rising",
                                          "falling",   "edge", "hold",   "since", "pulse",
                                          "gate",      "sum",  "dot",    "norm"};
      for (const auto& f : kFunctions) names.push_back(f.name);
      diagnostics().error(at(c.function), "unknown function '" + name + "'" +
                                              runtime::simulation::did_you_mean(name, names));
      return nullptr;
    }
    if (static_cast<int>(c.arguments.size()) != builtin->arity) {
      diagnostics().error(at(c.function), name + "() takes " + std::to_string(builtin->arity) +
                                              " argument" + (builtin->arity == 1 ? "" : "s") +
                                              ", but " + std::to_string(c.arguments.size()) +
                                              (c.arguments.size() == 1 ? " is" : " are") +
                                              " given");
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

  // The definition of the target signal: `x = integrate(...)` makes x the state itself.
  ExprPtr definition(const ast::Call& c) { return block(c, *find_block(c.function.name), target_); }

  static bool is_block(std::string_view name) { return find_block(name) != nullptr; }

 private:
  SourceLocation at(const x3::position_tagged& node) const { return located(scope_.file_, node); }
  Diagnostics& diagnostics() { return scope_.diagnostics_; }
  bool constant_mode() const { return parameter_limit_ >= 0; }

  // An argument, lowered as the expression around the call is (in constant mode, the target is
  // always -1).
  ExprPtr expression(const ast::Expression& e) {
    return constant_mode() ? scope_.lower_constant(e, parameter_limit_)
                           : scope_.lower_signal_expression(e, target_);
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
         {"input", "init", "min", "max", "reset", "to"},
         1,
         "integrate(u, init = 0, min = .., max = .., reset = event, to = value)"},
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
      // reset = event, to = value: both or neither (Modelica's reinit, Zelus' reset).
      if (((*args)[4] != nullptr) != ((*args)[5] != nullptr)) {
        const bool has_reset = (*args)[4] != nullptr;
        diagnostics().error(located(scope_.file_, *(*args)[has_reset ? 4 : 5]),
                            has_reset ? "integrate() has a 'reset' event but no 'to' value: "
                                        "integrate(u, reset = event, to = value)"
                                      : "integrate() has a 'to' value but no 'reset' event: "
                                        "integrate(u, reset = event, to = value)");
        return nullptr;
      }
      ExprPtr reset, reset_to;
      if ((*args)[4]) {
        reset = boolean(4);
        reset_to = expression(*(*args)[5]);
        if (!reset || !reset_to) return nullptr;
      }
      return integrate(input, initial, lower, upper, reset, reset_to, signal, where);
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
    ir::Module& m = scope_.module_;
    // der(v) of a vector state, lowered once per element: element k is der(v[k]).
    std::string x = path->parts[0].name;
    int signal = m.find_signal(x);
    if (const ir::VectorSignal* v = signal < 0 ? m.find_vector(x) : nullptr) {
      if (scope_.element < 0 || scope_.element >= v->size) {
        diagnostics().error(at(c), "der(" + x + ") is a vector (" + x + " has " +
                                       std::to_string(v->size) +
                                       " elements); use it where a vector is expected, e.g. "
                                       "'signal rate: real[" +
                                       std::to_string(v->size) + "] = der(" + x + ");'");
        return nullptr;
      }
      signal = v->first + scope_.element;
      x = m.signals[static_cast<std::size_t>(signal)].name;
    }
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

  // sum(v), dot(a, b), norm(v): a scalar from vectors. The arguments are lowered once per
  // element (so blocks in them are instantiated per element) and combined left to right.
  ExprPtr reduction(const ast::Call& c) {
    const std::string& name = c.function.name;
    const std::size_t arity = name == "dot" ? 2 : 1;
    if (c.arguments.size() != arity) {
      diagnostics().error(at(c.function), name + "() takes " + std::to_string(arity) + " argument" +
                                              (arity == 1 ? "" : "s") + ", but " +
                                              std::to_string(c.arguments.size()) +
                                              (c.arguments.size() == 1 ? " is" : " are") +
                                              " given");
      return nullptr;
    }
    int size = 0;
    for (const auto& a : c.arguments) {
      if (a.name) {
        diagnostics().error(at(*a.name), name + "() takes no named arguments");
        return nullptr;
      }
      const int n = expression_size(scope_, a.value);
      if (n < 0) return nullptr;
      if (n > 0 && size > 0 && n != size) {
        diagnostics().error(at(c.function), "dot() of vectors of different sizes, " +
                                                std::to_string(size) + " and " + std::to_string(n));
        return nullptr;
      }
      size = std::max(size, n);
    }
    const SourceLocation where = at(c.function);
    ExprPtr total;
    // A scalar argument is one term, in the element context around the call.
    for (int k = 0; k < std::max(size, 1); ++k) {
      const int saved = std::exchange(scope_.element, size > 0 ? k : scope_.element);
      std::vector<ExprPtr> terms;
      for (const auto& a : c.arguments) terms.push_back(expression(a.value));
      scope_.element = saved;
      for (const auto& t : terms) {
        if (!t) return nullptr;
      }
      if (name != "sum" && terms[0]->type == Type::boolean) {
        diagnostics().error(at(c.arguments[0]), name + "() needs numbers, not bools");
        return nullptr;
      }
      ExprPtr term = name == "sum"   ? terms[0]
                     : name == "dot" ? ir::binary(Op::multiply, terms[0], terms[1], where)
                                     : ir::binary(Op::multiply, terms[0], terms[0], where);
      total = total ? ir::binary(Op::add, total, term, where) : term;
    }
    if (name == "norm") return ir::call(ir::Function::sqrt, {total}, where);
    return total;
  }

  // The value of a constant expression of numbers (no parameters), or nullopt. Post-order
  // over an explicit stack, so arbitrarily deep trees cannot overflow the stack.
  static std::optional<double> fold(const ir::Expr& root) {
    struct Visit {
      const ir::Expr* e;
      bool operands_done;
    };
    std::vector<Visit> stack{{&root, false}};
    std::vector<double> values;
    while (!stack.empty()) {
      const Visit v = stack.back();
      stack.pop_back();
      const ir::Expr& e = *v.e;
      if (e.kind == ir::ExprKind::constant) {
        values.push_back(e.value);
        continue;
      }
      const bool negation = e.kind == ir::ExprKind::unary && e.op == Op::negate;
      const bool arithmetic =
          e.kind == ir::ExprKind::binary &&
          (e.op == Op::add || e.op == Op::subtract || e.op == Op::multiply || e.op == Op::divide);
      if (!negation && !arithmetic) return std::nullopt;
      if (!v.operands_done) {
        stack.push_back({&e, true});
        for (auto o = e.operands.rbegin(); o != e.operands.rend(); ++o) {
          stack.push_back({o->get(), false});
        }
        continue;
      }
      if (negation) {
        values.back() = -values.back();
        continue;
      }
      const double b = values.back();
      values.pop_back();
      double& a = values.back();
      switch (e.op) {
        case Op::add: a = a + b; break;
        case Op::subtract: a = a - b; break;
        case Op::multiply: a = a * b; break;
        default: a = a / b; break;
      }
    }
    return values.back();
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

  // integrate(u, init, min, max, reset, to): a continuous state with derivative u, set to `to`
  // where `reset` holds. As the whole definition of a signal it is that signal; elsewhere it
  // gets a hidden signal of its own.
  ExprPtr integrate(ExprPtr derivative, ExprPtr initial, ExprPtr lower, ExprPtr upper,
                    ExprPtr reset, ExprPtr reset_to, int signal, SourceLocation where) {
    ir::Module& m = scope_.module_;
    const std::string name = state_name("integral", signal);
    const int state = static_cast<int>(m.states.size());
    m.states.push_back({name, derivative, initial, lower, upper, where, reset, reset_to});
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

  Scope& scope_;
  int target_;
  int parameter_limit_;  // >= 0: constant mode
};

ExprPtr lower_call(Scope& scope, const ast::Call& call, int target, int parameter_limit) {
  CallLowering lowering(scope, target, parameter_limit);
  return lowering.call(call);
}

bool is_block(std::string_view name) {
  return CallLowering::is_block(name);
}

ExprPtr lower_block_definition(Scope& scope, const ast::Call& call, int signal) {
  CallLowering lowering(scope, signal, -1);
  return lowering.definition(call);
}

}  // namespace dyson::compiler::passes
