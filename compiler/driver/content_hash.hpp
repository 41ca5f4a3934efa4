// The cache keys of compiled code (driver/simulator_build's simulators, jit/object_cache's
// objects): 64-bit FNV-1a of what decides the code, as 16 hex digits. A key, not a security
// measure.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace dyson::compiler {

inline std::uint64_t fnv1a(std::string_view text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

inline std::string hex(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = digits[v & 15];
  return s;
}

}  // namespace dyson::compiler
