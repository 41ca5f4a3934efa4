#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>
#include <vector>

namespace dyson::runtime::simulation {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rolling rows of the dynamic-programming table (the transposition looks two rows back).
  const std::size_t n = b.size();
  std::vector<std::size_t> before(n + 1), previous(n + 1), current(n + 1);
  for (std::size_t j = 0; j <= n; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

std::string did_you_mean(std::string_view name, std::span<const std::string_view> known) {
  // Allow about one typo per three characters, at least one: "gian" -> "gain", but "x" is not
  // near every other one-letter name.
  const std::size_t threshold = std::max<std::size_t>(1, name.size() / 3);
  std::size_t best = threshold + 1;
  std::vector<std::string_view> nearest;
  for (std::string_view candidate : known) {
    // A bare name is also compared with a qualified name's last component ("omegaa" is near
    // "spring.omega"), at one more edit so that a near full name ranks first.
    std::size_t distance = edit_distance(name, candidate);
    const std::size_t dot = candidate.rfind('.');
    if (dot != std::string_view::npos && name.find('.') == std::string_view::npos) {
      distance = std::min(distance, edit_distance(name, candidate.substr(dot + 1)) + 1);
    }
    if (distance < best) {
      best = distance;
      nearest.clear();
    }
    if (distance == best && nearest.size() < 3) nearest.push_back(candidate);
  }
  if (nearest.empty()) return "";
  std::string text = "; did you mean ";
  for (std::size_t i = 0; i < nearest.size(); ++i) {
    if (i > 0) text += i + 1 == nearest.size() ? " or " : ", ";
    text += '\'';
    text += nearest[i];
    text += '\'';
  }
  text += '?';
  return text;
}

}  // namespace dyson::runtime::simulation
