#include "runtime/output/number_text.hpp"

#include <charconv>
#include <cmath>

namespace dyson::runtime::output {

char* write_double(char* out, double value) {
  return std::to_chars(out, out + max_double_chars, value).ptr;
}

std::string format_double(double value) {
  char text[max_double_chars];
  return std::string(text, write_double(text, value));
}

std::optional<double> parse_finite_double(std::string_view text) {
  // from_chars rejects a leading '+', which people type ("--set offset=+0.1").
  if (text.starts_with('+')) text.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size() ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

}  // namespace dyson::runtime::output
