// "Did you mean ...?" for a misspelt parameter or signal name.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace dyson::runtime::simulation {

// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions, so that the common
// typo "gian" for "gain" costs 1, not 2.
std::size_t edit_distance(std::string_view a, std::string_view b);

// Text to append to an "unknown name" message: "; did you mean 'gain'?" (up to three names at the
// smallest distance; a bare name is also compared with the last component of qualified names),
// or "" when nothing is close.
std::string did_you_mean(std::string_view name, std::span<const std::string_view> known);

}  // namespace dyson::runtime::simulation
