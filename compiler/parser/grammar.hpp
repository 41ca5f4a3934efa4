// The DND parser's entry point. X3 stays behind this header: callers see the AST only.
#pragma once

#include "compiler/parser/ast.hpp"

#include <cstddef>
#include <optional>
#include <string>

namespace dyson::compiler::parser {

struct ParseResult {
  std::optional<ast::File> file;  // set when the whole text parsed
  std::size_t error_offset = 0;   // otherwise: where the text went wrong
  std::string error_message;      // and why ("expected ';'")
};

// Parses one DND file's text. Node positions in the AST are byte offsets into `text`, which must
// outlive nothing: the AST holds copies of all strings.
ParseResult parse(const std::string& text);

}  // namespace dyson::compiler::parser
