#include "compiler/codegen/cpp_text.hpp"

#include <set>

namespace dyson::compiler::codegen {

namespace {

bool printable_ascii(unsigned char c) {
  return c >= 0x20 && c < 0x7f;
}

void append_octal(std::string& out, unsigned char c) {
  out += '\\';
  out += static_cast<char>('0' + ((c >> 6) & 7));
  out += static_cast<char>('0' + ((c >> 3) & 7));
  out += static_cast<char>('0' + (c & 7));
}

// A raw string's delimiter is at most 16 characters ([lex.string]); "dyson" and a number stay
// within it. Each `)` in the text rules out at most one delimiter (the characters up to the next
// `"`), so one of the first count(')') + 1 candidates is free.
std::string raw_delimiter(std::string_view text) {
  std::set<std::string_view, std::less<>> used;
  for (std::size_t at = text.find(')'); at != std::string_view::npos; at = text.find(')', at + 1)) {
    const std::size_t quote = text.find('"', at + 1);
    if (quote != std::string_view::npos && quote - at - 1 <= 16) {
      used.insert(text.substr(at + 1, quote - at - 1));
    }
  }
  std::string delimiter = "dyson";
  for (std::size_t k = 0; used.count(delimiter); ++k) delimiter = "dyson" + std::to_string(k);
  return delimiter;
}

}  // namespace

std::string cpp_string_literal(std::string_view text) {
  std::string out = "\"";
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\' || c == '?') {
      out += '\\';
      out += ch;
    } else if (printable_ascii(c)) {
      out += ch;
    } else {
      append_octal(out, c);
    }
  }
  return out + "\"";
}

std::string cpp_comment_text(std::string_view text) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\\') {
      out += "\\x5c";  // not "\\\\": a backslash must never be the text's last character
    } else if (c == '*' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "*\\";
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += digits[c >> 4];
      out += digits[c & 15];
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string cpp_embedded_text(std::string_view text) {
  bool plain = true;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    plain &= printable_ascii(c) || c == '\n' || c == '\t' || c >= 0x80;
  }
  if (plain) {
    const std::string delimiter = raw_delimiter(text);
    return "R\"" + delimiter + "(" + std::string(text) + ")" + delimiter + "\"";
  }
  std::string out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    end = end == std::string_view::npos ? text.size() : end + 1;
    out += (begin == 0 ? "" : "\n    ") + cpp_string_literal(text.substr(begin, end - begin));
    begin = end;
  }
  return out.empty() ? "\"\"" : out;
}

}  // namespace dyson::compiler::codegen
