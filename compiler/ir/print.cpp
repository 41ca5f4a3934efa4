#include "compiler/ir/print.hpp"

#include "compiler/diagnostics.hpp"

#include <charconv>

namespace dyson::compiler::ir {

namespace {

// DND precedence (docs/language.md), higher binds tighter.
int precedence(const Expr& e) {
  if (e.kind == ExprKind::select) return 1;
  if (e.kind == ExprKind::unary) return e.op == Op::logical_not ? 4 : 8;
  if (e.kind != ExprKind::binary) return 10;
  switch (e.op) {
    case Op::logical_or: return 2;
    case Op::logical_and: return 3;
    case Op::add:
    case Op::subtract: return 6;
    case Op::multiply:
    case Op::divide:
    case Op::modulo: return 7;
    case Op::power: return 9;
    default: return 5;  // comparisons
  }
}

const char* function_name(Function f) {
  using F = Function;
  switch (f) {
    case F::sin: return "sin";
    case F::cos: return "cos";
    case F::tan: return "tan";
    case F::asin: return "asin";
    case F::acos: return "acos";
    case F::atan: return "atan";
    case F::atan2: return "atan2";
    case F::sinh: return "sinh";
    case F::cosh: return "cosh";
    case F::tanh: return "tanh";
    case F::exp: return "exp";
    case F::log: return "log";
    case F::log10: return "log10";
    case F::sqrt: return "sqrt";
    case F::abs: return "abs";
    case F::floor: return "floor";
    case F::ceil: return "ceil";
    case F::min: return "min";
    case F::max: return "max";
    case F::pow: return "pow";
    case F::hypot: return "hypot";
    case F::sgn: return "sgn";
    case F::sign: return "sign";
    case F::clamp: return "clamp";
    case F::to_int: return "int";
  }
  return "?";
}

class Printer {
 public:
  explicit Printer(const Network& network) : network_(network) {}

  std::string print(const Expr& e, int context = 0) const {
    const int own = precedence(e);
    std::string text;
    switch (e.kind) {
      case ExprKind::constant: text = constant(e); break;
      case ExprKind::ref: text = name(e.ref); break;
      case ExprKind::unary:
        text = e.op == Op::logical_not ? "not " + print(*e.operands[0], own)
                                       : "-" + print(*e.operands[0], own + 1);
        break;
      case ExprKind::binary:
        text = print(*e.operands[0], own) + " " + std::string(op_spelling(e.op)) + " " +
               print(*e.operands[1], own + 1);
        break;
      case ExprKind::select:
        text = "if " + print(*e.operands[0]) + " then " + print(*e.operands[1]) + " else " +
               print(*e.operands[2]);
        break;
      case ExprKind::call: {
        text = std::string(function_name(e.function)) + "(";
        for (std::size_t i = 0; i < e.operands.size(); ++i) {
          text += (i ? ", " : "") + print(*e.operands[i]);
        }
        text += ")";
        break;
      }
    }
    return own < context ? "(" + text + ")" : text;
  }

 private:
  static std::string constant(const Expr& e) {
    if (e.type == Type::boolean) return e.value != 0 ? "true" : "false";
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, e.value);
    return std::string(buffer, result.ptr);
  }

  std::string name(const Ref& r) const {
    const auto i = static_cast<std::size_t>(r.index);
    switch (r.kind) {
      case RefKind::parameter: return network_.parameters[i].name;
      case RefKind::signal: return network_.signals[i].name;
      case RefKind::state: return "state(" + network_.states[i].name + ")";
      case RefKind::discrete: return "held(" + network_.discrete_states[i].name + ")";
      case RefKind::time: return "time";
      case RefKind::started: return "started";
      case RefKind::sensor: return sensor_name(r);
      case RefKind::instance_output: break;
    }
    throw InternalError("unelaborated reference printed");
  }

  // plant.joint.pos / .vel / .rate_x, or plant.target.quantity for a measured sensor.
  std::string sensor_name(const Ref& r) const {
    if (!network_.plant) return "plant.?";
    const Plant& plant = *network_.plant;
    const std::string prefix = plant.name + ".";
    const auto quantity = static_cast<SensorQuantity>(r.port);
    if (quantity == SensorQuantity::measured) {
      const auto& m = plant.measurements[static_cast<std::size_t>(r.index)];
      return prefix + m.target + "." + m.quantity;
    }
    for (const auto& joint : plant.joints) {
      const int first = quantity == SensorQuantity::position ? joint.q_index : joint.v_index;
      if (r.index < first) continue;
      if (joint.kind == JointKind::spherical && quantity == SensorQuantity::velocity &&
          r.index < first + 3) {
        return prefix + joint.name + ".rate_" + "xyz"[r.index - first];
      }
      if (r.index == first) {
        return prefix + joint.name + (quantity == SensorQuantity::position ? ".pos" : ".vel");
      }
    }
    return prefix + "?";
  }

  const Network& network_;
};

}  // namespace

std::string to_dnd(const Expr& e, const Network& network) {
  return Printer(network).print(e);
}

}  // namespace dyson::compiler::ir
