// "line:col" of a byte offset in JSON text, for the errors of the dynamics' JSON inputs (terrain
// files, `dyson dynamics` state files). nlohmann::json reports the byte after the error.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

namespace dyson::dynamics {

inline std::string json_line_col(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i + 1 < byte; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

}  // namespace dyson::dynamics
