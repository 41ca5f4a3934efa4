// The iterator and context types the DND grammar is instantiated with (one translation unit).
#pragma once

#include <boost/spirit/home/x3.hpp>

#include <optional>
#include <string>

namespace dyson::compiler::parser {

namespace x3 = boost::spirit::x3;

using Iterator = std::string::const_iterator;

// The first syntax error of a parse: where, and the whole message ("expected ';'").
struct SyntaxError {
  std::size_t offset = 0;
  std::string message;
};

// Shared with every rule through the context: the file's start (node positions are byte
// offsets from it), the error, once one has happened, and how deeply the rule being parsed is
// nested (parentheses, brackets, calls, unary operators, `if`, machines within states), which
// `nesting_limit` bounds so that no input can make the parser recurse without limit.
struct ParseState {
  Iterator begin;
  std::optional<SyntaxError> error;
  int depth = 0;
};

struct parse_state_tag;

}  // namespace dyson::compiler::parser
