#include "compiler/codegen/cpp_sections.hpp"

#include <algorithm>
#include <charconv>

namespace dyson::compiler::codegen {

namespace {

constexpr std::string_view kBegin = "#if !defined(DYSON_SECTION) || DYSON_SECTION == ";

}  // namespace

std::vector<std::size_t> plan_sections(const std::vector<Definition>& definitions,
                                       double section_cost) {
  double total = 0;
  for (const auto& d : definitions) total += d.cost;
  const auto sections = std::max<std::size_t>(1, static_cast<std::size_t>(total / section_cost));
  std::vector<std::size_t> first{0};
  double done = 0;
  for (std::size_t i = 0; i + 1 < definitions.size() && first.size() < sections; ++i) {
    done += definitions[i].cost;
    if (done * static_cast<double>(sections) >= total * static_cast<double>(first.size())) {
      first.push_back(i + 1);
    }
  }
  return first;
}

std::string section_begin(std::size_t k) {
  return std::string(kBegin) + std::to_string(k) + "\n\n";
}

std::string section_end(std::size_t k) {
  return "#endif  // section " + std::to_string(k) + "\n\n";
}

std::size_t section_count(std::string_view cpp) {
  std::size_t count = 1;
  for (std::size_t at = cpp.find(kBegin); at != std::string_view::npos;
       at = cpp.find(kBegin, at + 1)) {
    if (at > 0 && cpp[at - 1] != '\n') continue;
    const char* first = cpp.data() + at + kBegin.size();
    std::size_t k = 0;
    if (std::from_chars(first, cpp.data() + cpp.size(), k).ec == std::errc()) {
      count = std::max(count, k + 1);
    }
  }
  return count;
}

}  // namespace dyson::compiler::codegen
