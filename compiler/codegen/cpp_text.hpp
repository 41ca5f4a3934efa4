// Text from outside DND (URDF and terrain files, their names and paths, source paths) written
// into generated C++ as data: string literals, comments and embedded files that no byte of the
// text can end early or turn into code (docs/language.md, "Names from outside DND").
#pragma once

#include <string>
#include <string_view>

namespace dyson::compiler::codegen {

// A C++ string literal holding exactly `text`: printable ASCII as itself, except `"`, `\` and
// `?` (so no trigraph or escape forms), every other byte as a three-digit octal escape (octal,
// not `\x`, which would swallow a following hex digit).
std::string cpp_string_literal(std::string_view text);

// `text` made safe to stand inside a `//` or `/* */` comment: control bytes and DEL are written
// as escapes (`\n`, `\x1b`, a backslash `\x5c`), `*/` as `*\/`, so that no newline, line
// splice or comment end reaches the C++ compiler. Printable ASCII and UTF-8 stay readable.
std::string cpp_comment_text(std::string_view text);

// A C++ literal for a whole embedded file (a URDF model, a terrain): a raw string when the text
// is plain (printable ASCII, UTF-8, tabs and newlines), with a delimiter of at most 16
// characters that the text does not contain; otherwise an escaped literal, split at newlines.
std::string cpp_embedded_text(std::string_view text);

}  // namespace dyson::compiler::codegen
