// The one translation unit that instantiates the DND grammar.
#include "compiler/parser/grammar.hpp"

#include "compiler/parser/grammar_def.hpp"

namespace dyson::compiler::parser {

ParseResult parse(const std::string& text) {
  ParseState state{text.begin(), std::nullopt};
  ast::File file;
  Iterator first = text.begin();
  const auto parser = x3::with<parse_state_tag>(std::ref(state))[grammar::file];
  const bool ok = x3::phrase_parse(first, text.end(), parser, grammar::skipper, file);
  ParseResult result;
  if (ok && !state.error) {
    result.file = std::move(file);
    return result;
  }
  if (state.error) {
    result.error_offset = state.error->offset;
    result.error_message = "expected " + state.error->expected;
  } else {
    result.error_offset = static_cast<std::size_t>(first - text.begin());
    result.error_message = "expected 'module', 'system', 'const' or 'import'";
  }
  return result;
}

}  // namespace dyson::compiler::parser
