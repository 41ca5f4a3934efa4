#include "compiler/driver/depfile.hpp"

#include <set>

namespace dyson::compiler {

namespace fs = std::filesystem;

namespace {

// Make's and Ninja's depfile syntax: a space would end the name and '#' start a comment; '$' is
// their variable sign. Both read "\ " as a space, "\#" as '#' and "$$" as '$'.
std::optional<std::string> escaped(const fs::path& path) {
  std::string out;
  for (char c : fs::absolute(path).lexically_normal().string()) {
    if (c == '\n' || c == '\r') return std::nullopt;
    if (c == ' ' || c == '#') out.push_back('\\');
    if (c == '$') out.push_back('$');
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::optional<std::string> make_depfile(const fs::path& target,
                                        const std::vector<fs::path>& prerequisites) {
  auto text = escaped(target);
  if (!text) return std::nullopt;
  text->push_back(':');
  std::set<std::string> listed;
  for (const fs::path& path : prerequisites) {
    const auto name = escaped(path);
    if (!name) return std::nullopt;
    if (!listed.insert(*name).second) continue;
    text->append(" \\\n  ").append(*name);
  }
  text->push_back('\n');
  return text;
}

}  // namespace dyson::compiler
