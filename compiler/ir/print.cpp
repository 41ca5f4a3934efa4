#include "compiler/ir/print.hpp"

#include "compiler/diagnostics.hpp"
#include "compiler/ir/text_walk.hpp"

#include <charconv>
#include <vector>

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
    case F::wrap: return "wrap";
    case F::deg: return "deg";
    case F::rad: return "rad";
  }
  return "?";
}

class Printer {
 public:
  explicit Printer(const Network& network) : network_(network) {}

  // Without recursion (ir/text_walk.hpp), so that arbitrarily deep trees can be printed.
  std::string print(const Expr& root) const {
    const auto piece = TextPiece::literal;
    const auto operand = [](const Expr& e, int context) { return TextPiece::operand(e, context); };
    return print_top_down(
        root, [&](const TextPiece& item, std::string& out, std::vector<TextPiece>& parts) {
          const Expr& e = *item.e;
          const int own = precedence(e);
          const bool wrap = own < item.context;
          if (wrap) parts.push_back(piece("("));
          switch (e.kind) {
            case ExprKind::constant:
            case ExprKind::ref:
              out += wrap ? "(" : "";
              out += e.kind == ExprKind::constant ? constant(e) : name(e.ref);
              out += wrap ? ")" : "";
              return;
            case ExprKind::unary:
              parts.push_back(piece(e.op == Op::logical_not ? "not " : "-"));
              parts.push_back(operand(*e.operands[0], e.op == Op::logical_not ? own : own + 1));
              break;
            case ExprKind::binary:
              parts.push_back(operand(*e.operands[0], own));
              parts.push_back(piece(" "));
              parts.push_back(piece(op_spelling(e.op).data()));
              parts.push_back(piece(" "));
              parts.push_back(operand(*e.operands[1], own + 1));
              break;
            case ExprKind::select:
              parts.push_back(piece("if "));
              parts.push_back(operand(*e.operands[0], 0));
              parts.push_back(piece(" then "));
              parts.push_back(operand(*e.operands[1], 0));
              parts.push_back(piece(" else "));
              parts.push_back(operand(*e.operands[2], 0));
              break;
            case ExprKind::call:
              parts.push_back(piece(function_name(e.function)));
              parts.push_back(piece("("));
              for (std::size_t i = 0; i < e.operands.size(); ++i) {
                if (i) parts.push_back(piece(", "));
                parts.push_back(operand(*e.operands[i], 0));
              }
              parts.push_back(piece(")"));
              break;
          }
          if (wrap) parts.push_back(piece(")"));
        });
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
