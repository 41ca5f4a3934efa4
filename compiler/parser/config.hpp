// The iterator and context types the DND grammar is instantiated with (one translation unit).
#pragma once

#include <boost/spirit/home/x3.hpp>

#include <optional>
#include <string>

namespace dyson::compiler::parser {

namespace x3 = boost::spirit::x3;

using Iterator = std::string::const_iterator;

// The first expectation failure of a parse: where and what the grammar expected.
struct SyntaxError {
  std::size_t offset = 0;
  std::string expected;
};

// Shared with every rule through the context: the file's start (node positions are byte
// offsets from it) and the error, once one has happened.
struct ParseState {
  Iterator begin;
  std::optional<SyntaxError> error;
};

struct parse_state_tag;

}  // namespace dyson::compiler::parser
