// The one translation unit that instantiates the DND grammar.
#include "compiler/parser/grammar.hpp"

#include "compiler/parser/grammar_def.hpp"

#include <algorithm>
#include <cctype>
#include <new>
#include <optional>
#include <string_view>
#include <utility>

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

bool is_word_byte(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// Where the next token starts at or after `offset`: past blanks and comments, as the skipper
// reads them (a block comment that is never closed runs to the end).
std::size_t next_token(const std::string& text, std::size_t offset) {
  std::size_t i = offset;
  while (i < text.size()) {
    if (std::string_view(" \t\n\r\f\v").find(text[i]) != std::string_view::npos) {
      ++i;
    } else if (text.compare(i, 2, "//") == 0) {
      i = std::min(text.find('\n', i), text.size());
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t end = text.find("*/", i + 2);
      i = end == std::string::npos ? text.size() : end + 2;
    } else {
      break;
    }
  }
  return i;
}

// Just past the last token that starts before `offset`, read as the skipper and the grammar's
// words read the text (or `offset` itself, should a token span it). X3 reports an expectation
// failure sometimes there and sometimes past the blanks after it (a failed optional `'['` has
// skipped them), so errors are placed from here.
std::size_t end_of_token_before(const std::string& text, std::size_t offset) {
  std::size_t end = 0;
  for (std::size_t i = next_token(text, 0); i < offset; i = next_token(text, end)) {
    if (text[i] == '"') {
      const std::size_t close = text.find_first_of("\"\n", i + 1);
      end = close == std::string::npos ? text.size() : close + (text[close] == '"' ? 1 : 0);
    } else if (is_word_byte(text[i])) {
      end = i;
      while (end < text.size() && is_word_byte(text[end])) ++end;
    } else {
      end = i + 1;
    }
  }
  return std::min(end, offset);
}

// The name or number that ends at `end` ("entry" in "entry k"), or that starts at `begin`.
std::string_view word_ending_at(const std::string& text, std::size_t end) {
  std::size_t begin = end;
  while (begin > 0 && is_word_byte(text[begin - 1])) --begin;
  return std::string_view(text).substr(begin, end - begin);
}
std::string_view word_starting_at(const std::string& text, std::size_t begin) {
  std::size_t end = begin;
  while (end < text.size() && is_word_byte(text[end])) ++end;
  return std::string_view(text).substr(begin, end - begin);
}

// The slips a newcomer makes that a bare "expected ..." does not explain: other languages'
// operators, ':=' for '=', '=' for '==', 'entry' without its braces. `previous_end` is just past
// the last token that parsed, `token` where the offending one starts.
std::optional<std::pair<std::size_t, std::string>> slip_hint(const std::string& text,
                                                             std::size_t previous_end,
                                                             std::size_t token,
                                                             const std::string& message) {
  if (token >= text.size()) return std::nullopt;
  const char c = text[token];
  // Between modules only a stray ';' has a likely meaning: the operators below are expressions'.
  if (message == "expected 'module', 'system', 'const' or 'import'") {
    if (c == ';') {
      return std::pair{token, std::string("no ';' follows the '}' that closes a module")};
    }
    std::string word(word_starting_at(text, token));
    for (char& letter : word)
      letter = static_cast<char>(std::tolower(static_cast<unsigned char>(letter)));
    if (word == "module" || word == "system" || word == "const" || word == "import") {
      return std::pair{token, "DND's keywords are written in lower case: '" + word + "'"};
    }
    return std::nullopt;
  }
  const char after = token + 1 < text.size() ? text[token + 1] : '\0';
  if (c == ':' && after == '=') {
    return std::pair{token, std::string("a definition is written with '=', not ':='")};
  }
  if (c == '=' && token > 0 && text[token - 1] == ':') {
    return std::pair{token - 1, std::string("a definition is written with '=', not ':='")};
  }
  if (message == "expected '='" && word_ending_at(text, previous_end) == "entry") {
    const std::string_view name = word_starting_at(text, token);
    return std::pair{previous_end - 5, "an entry action is a block: 'entry { " +
                                           std::string(name.empty() ? "x" : name) + " = ...; }'"};
  }
  const std::string_view before = word_ending_at(text, previous_end);
  if (c == '=' && message == "expected an expression" &&
      (before == "gate" || before == "error" || before == "hold")) {
    return std::pair{token, "a FOX unit's clause takes no '=': '" + std::string(before) + " x;'"};
  }
  // After a whole operand ("expected ';'", "expected 'then'"), not where one should be.
  if (c == '=' && after != '=' && message != "expected '='" &&
      message != "expected an expression") {
    const std::string_view left = before;
    const std::string_view right = word_starting_at(text, next_token(text, token + 1));
    const std::string example = !left.empty() && !right.empty()
                                    ? ": '" + std::string(left) + " == " + std::string(right) + "'"
                                    : "";
    return std::pair{token, "'=' defines a signal; to compare, write '=='" + example};
  }
  // Two operands in a row on one line: a type without its ':', a unit DND does not know, a
  // product without its '*', a call without its parentheses.
  const std::string_view next = word_starting_at(text, token);
  if (message == "expected ';'" && !before.empty() && !next.empty() &&
      text.find('\n', previous_end) >= token) {
    const std::string operand(before);
    if (next == "real" || next == "bool" || next == "int") {
      return std::pair{token, "a type follows a ':': '" + operand + ": " + std::string(next) + "'"};
    }
    if (std::isdigit(static_cast<unsigned char>(before.front())) != 0) {
      if (next == "sec" || next == "secs" || next == "seconds" || next == "msec" || next == "hz" ||
          next == "Hertz") {
        return std::pair{token, std::string("the units are s, ms and Hz: '0.5 s', '100 Hz'")};
      }
      return std::pair{
          token, "a product is written with '*': '" + operand + " * " + std::string(next) + "'"};
    }
    return std::pair{token, std::string("two operands in a row: an operator ('*', '+', ...) or a "
                                        "call's parentheses ('sin(x)') goes between them")};
  }
  if (c == ';' && (message == "expected ')'" || message == "expected ']'")) {
    return std::pair{token, std::string("the items of a list are separated by ',', not ';'")};
  }
  if (c == '&') return std::pair{token, std::string("DND writes 'and' where C writes '&&'")};
  if (c == '|') return std::pair{token, std::string("DND writes 'or' where C writes '||'")};
  if (c == '!' && after != '=') {
    return std::pair{token, std::string("DND writes 'not' where C writes '!'")};
  }
  if (c == '*' && token > 0 && text[token - 1] == '*') {
    return std::pair{token - 1, std::string("a power is written with '^': 'x ^ 2'")};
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
  // An expectation failure is shown on the offending token, except a closer missing at a line's
  // end, which is shown just past the line's last token.
  if (result.error_message.rfind("expected ", 0) == 0) {
    const std::size_t previous_end = end_of_token_before(text, result.error_offset);
    const std::size_t token = next_token(text, previous_end);
    if (const auto hint = slip_hint(text, previous_end, token, result.error_message)) {
      result.hint_offset = hint->first;
      result.hint = hint->second;
    }
    // A missing closer (`expected ';'`, `')'`, `']'`, a string's '"') belongs at the end of the
    // line it ends.
    const std::string& m = result.error_message;
    const bool closer = m == "expected ';'" || m == "expected ')'" || m == "expected ']'" ||
                        m.rfind("expected the closing '\"'", 0) == 0;
    const bool same_line = text.find('\n', previous_end) >= token;
    result.error_offset = token < text.size() && (same_line || !closer) ? token : previous_end;
  }
  if (result.error_offset < text.size()) {
    const auto byte = static_cast<unsigned char>(text[result.error_offset]);
    if (byte > 127) result.error_message = not_ascii_message(byte);
  }
  return result;
}

}  // namespace dyson::compiler::parser
