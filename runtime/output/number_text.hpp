// Doubles to text and back, exactly: the shortest text that parses back to the same bits
// (std::to_chars), so that traces and forwarded options lose nothing and do not depend on locale.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace dyson::runtime::output {

// The longest text `std::to_chars` writes for a double in its shortest form
// ("-2.2250738585072014e-308" is 24 characters).
inline constexpr int max_double_chars = 32;

// Writes the shortest round-trip form of `value` at `out` (at least max_double_chars free) and
// returns the end of the text. Allocates nothing.
char* write_double(char* out, double value);

std::string format_double(double value);

// The whole of `text` as a finite double ("1", "-2.5e-3", "+4"), or nullopt.
std::optional<double> parse_finite_double(std::string_view text);

}  // namespace dyson::runtime::output
