// The DND parser's entry point. X3 stays behind this header: callers see the AST only.
#pragma once

#include "compiler/parser/ast.hpp"

#include <cstddef>
#include <optional>
#include <string>

namespace dyson::compiler::parser {

// The parser's documented limits (docs/language.md, "Limits"), as clang's -fbracket-depth.
// Nesting: parentheses, brackets, call argument lists, unary operators, `if` within `if`, and
// machines within states, counted together. 256 levels keep the parser's stack well under 1 MiB.
inline constexpr int kNestingLimit = 256;
// A source file's size in bytes: 64 MiB bounds the memory that the syntax tree can take.
inline constexpr std::size_t kSourceSizeLimit = std::size_t{64} << 20;

struct ParseResult {
  std::optional<ast::File> file;  // set when the whole text parsed
  std::size_t error_offset = 0;   // otherwise: where the text went wrong
  std::string error_message;      // and why ("expected ';'")
  // What was probably meant, when the text matches a common slip ('=' where '==' compares):
  // shown as a note after the error; empty when there is none.
  std::size_t hint_offset = 0;
  std::string hint;
};

// Parses one DND file's text. Node positions in the AST are byte offsets into `text`, which must
// outlive nothing: the AST holds copies of all strings. Never throws for any text: a syntax
// error, an unterminated comment, nesting past kNestingLimit and a text past kSourceSizeLimit
// all come back as a located error. Flat chains (`a + b + ...`, argument lists) of any length
// parse without recursion; they come back as flat lists (Expression::rest). A syntax error
// points at the token that went wrong, except that a missing ';', ')', ']' or '"' whose place is at
// the end of a line is reported just past that line's last token.
ParseResult parse(const std::string& text);

}  // namespace dyson::compiler::parser
