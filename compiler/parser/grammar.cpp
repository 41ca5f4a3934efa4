// The one translation unit that instantiates the DND grammar.
#include "compiler/parser/grammar.hpp"

#include "compiler/parser/grammar_def.hpp"

#include <new>
#include <optional>

namespace dyson::compiler::parser {

namespace {
std::string size_limit_message(std::size_t size) {
  return "this file is " + std::to_string(size >> 20) + " MiB; DND files are limited to " +
         std::to_string(kSourceSizeLimit >> 20) +
         " MiB (docs/language.md, Limits): split it into files that import each other";
}

// What a parse that stopped at a byte above 127 says: UTF-8 (or anything else) can only be in
// strings and comments, and a name copied from a word processor is easier fixed once named so.
std::string not_ascii_message(unsigned char byte) {
  constexpr char kHex[] = "0123456789abcdef";
  return std::string("a character that is not ASCII (a byte 0x") + kHex[byte >> 4] +
         kHex[byte & 15] +
         "): outside strings and comments, DND is written in ASCII (names: letters, digits, '_')";
}

// Where a block comment opens that is never closed, read as the skipper reads the text: `/*`
// in a line comment or in a string opens nothing (strings end at their line's end).
std::optional<std::size_t> find_unterminated_comment(const std::string& text) {
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] == '"') {
      const std::size_t end = text.find_first_of("\"\n", i + 1);
      if (end == std::string::npos) return std::nullopt;
      i = end;
    } else if (text.compare(i, 2, "//") == 0) {
      i = text.find('\n', i);
      if (i == std::string::npos) return std::nullopt;
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t end = text.find("*/", i + 2);
      if (end == std::string::npos) return i;
      i = end + 1;
    }
  }
  return std::nullopt;
}
}  // namespace

ParseResult parse(const std::string& text) {
  ParseResult result;
  if (text.size() > kSourceSizeLimit) {
    result.error_message = size_limit_message(text.size());
    return result;
  }
  ParseState state{text.begin(), std::nullopt};
  ast::File file;
  Iterator first = text.begin();
  bool ok = false;
  // The file rule's handler catches expectation failures; what is left (one thrown outside any
  // rule, a parser's own exception) becomes a located error too: nothing escapes the parser.
  try {
    const auto parser = x3::with<parse_state_tag>(std::ref(state))[grammar::file];
    ok = x3::phrase_parse(first, text.end(), parser, grammar::skipper, file);
  } catch (const x3::expectation_failure<Iterator>& failure) {
    if (!state.error) {
      state.error = SyntaxError{static_cast<std::size_t>(failure.where() - text.begin()),
                                grammar::expected_text(failure.which())};
    }
  } catch (const std::bad_alloc&) {
    state.error = SyntaxError{static_cast<std::size_t>(first - text.begin()),
                              "out of memory while parsing this file"};
  } catch (const std::exception& e) {
    if (!state.error) {
      state.error = SyntaxError{static_cast<std::size_t>(first - text.begin()),
                                std::string("cannot parse this: ") + e.what()};
    }
  }
  if (const auto comment = find_unterminated_comment(text);
      comment && (ok || !state.error ||
                  text.find_first_not_of(" \t\r\n\f\v", state.error->offset) >= *comment)) {
    state.error = SyntaxError{
        *comment,
        "this comment is never closed: a '/*' comment must be closed before the end of the file"};
  }
  if (ok && !state.error) {
    result.file = std::move(file);
    return result;
  }
  if (state.error) {
    result.error_offset = state.error->offset;
    result.error_message = state.error->message;
  } else {
    result.error_offset = static_cast<std::size_t>(first - text.begin());
    result.error_message = "expected 'module', 'system', 'const' or 'import'";
  }
  if (result.error_offset < text.size()) {
    const auto byte = static_cast<unsigned char>(text[result.error_offset]);
    if (byte > 127) result.error_message = not_ascii_message(byte);
  }
  return result;
}

}  // namespace dyson::compiler::parser
