// A Make-style depfile ("OUT: IN IN ..."), as `dyson emit --depfile` writes it for build systems
// (CMake's add_custom_command(DEPFILE), Ninja, Make): the generated file depends on the DND file,
// every import, and the plants' models and terrains, so an edit to any of them emits again.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dyson::compiler {

// `target: prerequisite...` with one prerequisite per line, each path absolute and escaped for
// Make and Ninja (a backslash before a space or '#', '$' doubled). Duplicates are listed once.
// nullopt when a path holds a newline, which no depfile can say.
std::optional<std::string> make_depfile(const std::filesystem::path& target,
                                        const std::vector<std::filesystem::path>& prerequisites);

}  // namespace dyson::compiler
