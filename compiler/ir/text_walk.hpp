// Printing an expression tree as text without recursion, for the IR printer (ir/print) and the
// C++ emitter (codegen/cpp_expression): arbitrarily deep trees (a million-term sum is a
// left-leaning tree a million levels deep) cannot overflow the stack, and all text is appended
// to one string, never copied from level to level.
#pragma once

#include "compiler/ir/expr.hpp"

#include <string>
#include <vector>

namespace dyson::compiler::ir {

// One piece of a node's text: an operand to print in a context, or text as it is.
struct TextPiece {
  const Expr* e = nullptr;  // an operand, or
  const char* text = "";    // text to append as it is
  int context = 0;          // the precedence of the operator around `e`
  bool right_side = false;  // `e` is that operator's right operand

  static TextPiece literal(const char* text) { return {nullptr, text, 0, false}; }
  static TextPiece operand(const Expr& e, int context, bool right_side = false) {
    return {&e, "", context, right_side};
  }
};

// Top down with an explicit worklist, which works because whether a node needs parentheses
// depends only on its own operator and its context. `expand(piece, out, parts)` either appends
// the text of `*piece.e` to `out` (a leaf) or puts its pieces into `parts` in reading order.
template <typename Expand>
std::string print_top_down(const Expr& root, const Expand& expand) {
  std::string out;
  std::vector<TextPiece> stack{TextPiece::operand(root, 0)};
  std::vector<TextPiece> parts;
  while (!stack.empty()) {
    const TextPiece piece = stack.back();
    stack.pop_back();
    if (!piece.e) {
      out += piece.text;
      continue;
    }
    parts.clear();
    expand(piece, out, parts);
    stack.insert(stack.end(), parts.rbegin(), parts.rend());
  }
  return out;
}

}  // namespace dyson::compiler::ir
