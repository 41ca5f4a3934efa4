#include "compiler/codegen/cpp_expression.hpp"

#include "compiler/diagnostics.hpp"
#include "compiler/ir/text_walk.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace dyson::compiler::codegen {

namespace {

using ir::Op;

// C++ precedence, higher binds tighter.
constexpr int kTernary = 1, kOr = 2, kAnd = 3, kEquality = 5, kRelational = 6, kAdditive = 7,
              kMultiplicative = 8, kUnary = 9, kPrimary = 10;

int precedence(Op op) {
  switch (op) {
    case Op::logical_or: return kOr;
    case Op::logical_and: return kAnd;
    case Op::equal:
    case Op::not_equal: return kEquality;
    case Op::less:
    case Op::less_equal:
    case Op::greater:
    case Op::greater_equal: return kRelational;
    case Op::add:
    case Op::subtract: return kAdditive;
    case Op::multiply:
    case Op::divide: return kMultiplicative;
    case Op::negate:
    case Op::logical_not: return kUnary;
    case Op::modulo:
    case Op::power: return kPrimary;  // printed as calls
  }
  return kPrimary;
}

const char* cpp_operator(Op op) {
  switch (op) {
    case Op::logical_or: return "||";
    case Op::logical_and: return "&&";
    case Op::logical_not: return "!";
    case Op::negate: return "-";
    default: return ir::op_spelling(op).data();
  }
}

const char* cpp_function(ir::Function f) {
  using F = ir::Function;
  switch (f) {
    case F::sin: return "std::sin";
    case F::cos: return "std::cos";
    case F::tan: return "std::tan";
    case F::asin: return "std::asin";
    case F::acos: return "std::acos";
    case F::atan: return "std::atan";
    case F::atan2: return "std::atan2";
    case F::sinh: return "std::sinh";
    case F::cosh: return "std::cosh";
    case F::tanh: return "std::tanh";
    case F::exp: return "std::exp";
    case F::log: return "std::log";
    case F::log10: return "std::log10";
    case F::sqrt: return "std::sqrt";
    case F::abs: return "std::fabs";
    case F::floor: return "std::floor";
    case F::ceil: return "std::ceil";
    case F::min: return "std::fmin";
    case F::max: return "std::fmax";
    case F::pow: return "std::pow";
    case F::hypot: return "std::hypot";
    case F::sgn: return "dyson::runtime::sgn";
    case F::sign: return "dyson::runtime::sign";
    case F::clamp: return "dyson::runtime::clamp";
    case F::to_int: return "std::trunc";
    case F::wrap: return "dyson::runtime::wrap";
    case F::deg: return "dyson::runtime::deg";
    case F::rad: return "dyson::runtime::rad";
  }
  return "?";
}

}  // namespace

std::string cpp_real_literal(double value) {
  if (!std::isfinite(value)) throw InternalError("non-finite constant in generated code");
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

std::string CppExpression::emit(const ir::Expr& root) const {
  // g++ recurses over an expression's depth and crashes on a sum of 100,000 terms written out
  // as one expression. A tree deeper than kSplitDepth is therefore cut, bottom up, into
  // temporaries of at most that depth in an immediately called lambda:
  //   [&] { const volatile auto t0 = a + ... + a; const volatile auto t1 = t0 + ... + a;
  //         return t1 + ... + a; }()
  // `auto` keeps each part's C++ type, so values, and the order in which floating-point
  // operations happen, are exactly those of the single expression. `volatile` keeps g++'s
  // optimiser from joining the parts back into one chain of SSA definitions, which crashes it
  // at -O2 as the single expression does. A part under an operand that && || ?: may skip must
  // stay unevaluated until its operand is: it becomes a lambda, defined in the same flat list
  // and called where the part was,
  //   const auto f0 = [&] { const volatile auto v = b + ... + b; return v; };
  //   return c ? f0() + ... + b : 0.0;
  // Shallower trees, all hand-written ones, print as one expression.
  constexpr int kSplitDepth = 200;
  struct Visit {
    const ir::Expr* e;
    bool conditional;  // under an operand that && || ?: may skip
    std::size_t next = 0;
    int height = 0;  // of the operands seen so far, cut-out parts counting as leaves
  };
  std::unordered_map<const ir::Expr*, std::string> names;
  std::string statements;
  std::vector<Visit> stack{{&root, false}};
  int child_height = 0;
  while (!stack.empty()) {
    Visit& top = stack.back();
    if (top.next > 0) top.height = std::max(top.height, child_height);
    if (top.next < top.e->operands.size() && !names.count(top.e)) {
      const std::size_t k = top.next++;
      const bool skippable =
          (top.e->kind == ir::ExprKind::binary &&
           (top.e->op == Op::logical_and || top.e->op == Op::logical_or) && k == 1) ||
          (top.e->kind == ir::ExprKind::select && k > 0);
      const ir::Expr* child = top.e->operands[k].get();
      stack.push_back({child, top.conditional || skippable});
      continue;
    }
    const Visit done = top;
    stack.pop_back();
    child_height = names.count(done.e) ? 0 : done.height + 1;
    if (child_height >= kSplitDepth && !stack.empty()) {
      const std::string number = std::to_string(names.size());
      const std::string part = emit_tree(*done.e, names);
      if (done.conditional) {
        statements += "const auto f" + number + " = [&] { const volatile auto v = " + part +
                      "; return v; }; ";
        names.emplace(done.e, "f" + number + "()");
      } else {
        statements += "const volatile auto t" + number + " = " + part + "; ";
        names.emplace(done.e, "t" + number);
      }
      child_height = 0;
    }
  }
  if (names.empty()) return emit_tree(root, names);
  return "[&] { " + statements + "return " + emit_tree(root, names) + "; }()";
}

std::string CppExpression::emit_tree(
    const ir::Expr& root, const std::unordered_map<const ir::Expr*, std::string>& names) const {
  // Without recursion (ir/text_walk.hpp), so that arbitrarily deep trees can be printed.
  using Piece = ir::TextPiece;
  const auto piece = Piece::literal;
  const auto operand = Piece::operand;
  return ir::print_top_down(root, [&](const Piece& item, std::string& out,
                                      std::vector<Piece>& parts) {
    const ir::Expr& e = *item.e;
    if (&e != &root) {
      if (const auto named = names.find(&e); named != names.end()) {
        out += named->second;
        return;
      }
    }
    const auto needs = [&](int own) {
      return own < item.context || (item.right_side && own == item.context);
    };
    switch (e.kind) {
      case ir::ExprKind::constant:
        if (e.type == ir::Type::boolean) {
          out += e.value != 0 ? "true" : "false";
        } else if (e.value < 0 && needs(kUnary)) {
          out += "(" + cpp_real_literal(e.value) + ")";
        } else {
          out += cpp_real_literal(e.value);
        }
        return;
      case ir::ExprKind::ref: out += emit_ref(e); return;
      case ir::ExprKind::unary: {
        // Unary operands print at the next level up, so "- -x" comes out as "-(-x)".
        const bool wrap = needs(kUnary);
        if (wrap) parts.push_back(piece("("));
        parts.push_back(piece(cpp_operator(e.op)));
        parts.push_back(operand(*e.operands[0], kUnary, true));
        if (wrap) parts.push_back(piece(")"));
        break;
      }
      case ir::ExprKind::binary: {
        const auto& a = *e.operands[0];
        const auto& b = *e.operands[1];
        if (e.op == Op::modulo || e.op == Op::power) {
          parts.push_back(piece(e.op == Op::modulo ? "std::fmod(" : "std::pow("));
          parts.push_back(operand(a, 0, false));
          parts.push_back(piece(", "));
          parts.push_back(operand(b, 0, false));
          parts.push_back(piece(")"));
          break;
        }
        const int own = precedence(e.op);
        // Comparisons do not chain in DND, and `and` inside `or` reads better bracketed: both
        // get parentheses around such operands, as -Wparentheses would ask of hand-written
        // code.
        int operand_context = own;
        if (ir::is_comparison(e.op)) operand_context = kAdditive;
        if (e.op == Op::logical_or) operand_context = kAnd + 1;
        const bool is_crossing = crossings_ != nullptr && crossings_->count(&e) != 0;
        // A crossing is a call, which needs no parentheses around it.
        const bool wrap = !is_crossing && needs(own);
        if (wrap) parts.push_back(piece("("));
        // Appended at once: it comes before every piece of this node's text.
        if (is_crossing) {
          out += "dyson::runtime::crossing(crossing_[" + std::to_string(crossings_->at(&e)) + "], ";
        }
        parts.push_back(operand(a, operand_context, false));
        parts.push_back(piece(" "));
        parts.push_back(piece(cpp_operator(e.op)));
        parts.push_back(piece(" "));
        parts.push_back(operand(b, operand_context, true));
        if (is_crossing) parts.push_back(piece(")"));
        if (wrap) parts.push_back(piece(")"));
        break;
      }
      case ir::ExprKind::select: {
        const bool wrap = needs(kTernary);
        if (wrap) parts.push_back(piece("("));
        parts.push_back(operand(*e.operands[0], kTernary + 1, false));
        parts.push_back(piece(" ? "));
        parts.push_back(operand(*e.operands[1], kTernary + 1, false));
        parts.push_back(piece(" : "));
        parts.push_back(operand(*e.operands[2], kTernary + 1, false));
        if (wrap) parts.push_back(piece(")"));
        break;
      }
      case ir::ExprKind::call:
        parts.push_back(piece(cpp_function(e.function)));
        parts.push_back(piece("("));
        for (std::size_t i = 0; i < e.operands.size(); ++i) {
          if (i) parts.push_back(piece(", "));
          parts.push_back(operand(*e.operands[i], 0, false));
        }
        parts.push_back(piece(")"));
        break;
      default: throw InternalError("unknown expression kind");
    }
  });
}

std::string CppExpression::emit_ref(const ir::Expr& e) const {
  const ir::Ref& r = e.ref;
  switch (r.kind) {
    case ir::RefKind::parameter: return names_.parameter(r.index);
    case ir::RefKind::signal: return names_.signal(r.index);
    case ir::RefKind::state: return "x_[" + std::to_string(r.index) + "]";
    case ir::RefKind::time: return "t_";
    case ir::RefKind::discrete: return names_.discrete(r.index);
    case ir::RefKind::started: return "started_";
    case ir::RefKind::sensor: {
      if (!plant_) throw InternalError("sensor read without a plant");
      const std::string index = std::to_string(r.index);
      switch (static_cast<ir::SensorQuantity>(r.port)) {
        case ir::SensorQuantity::position: return "io_.q[" + index + "]";
        case ir::SensorQuantity::velocity: return "io_.v[" + index + "]";
        case ir::SensorQuantity::measured: {
          const auto& m = plant_->measurements[static_cast<std::size_t>(r.index)];
          const std::string value = "io_.measurements[" + index + "]";
          return m.type == ir::Type::boolean ? "(" + value + " != 0.0)" : value;
        }
      }
      throw InternalError("unknown sensor quantity");
    }
    case ir::RefKind::instance_output: break;
  }
  throw InternalError("unelaborated reference in generated code");
}

}  // namespace dyson::compiler::codegen
