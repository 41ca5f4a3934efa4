// Sections: a large generated network's function definitions are split into sections that
// `dyson build` compiles as translation units of their own, in parallel. Each section is wrapped
// in `#if !defined(DYSON_SECTION) || DYSON_SECTION == k`, so the file stays one readable file:
// compiled without DYSON_SECTION it defines everything; with -DDYSON_SECTION=k, only section k
// (every compile still sees the class definition above the sections).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace dyson::compiler::codegen {

// A function definition and what it costs g++ to compile, in lines of statements (a line of a
// constant table costs about a twentieth of one).
struct Definition {
  std::string text;
  double cost = 0;
};

// About what g++ -O2 compiles in 6 s: a section's own compile then outweighs the class
// definition that every section parses again.
inline constexpr double kSectionCost = 16000;

// Groups whole definitions, in order, into sections of at least `section_cost` each (one section
// when they cost less than two), cutting where the running cost passes each section's share.
// Returns the index of each section's first definition (the first is 0).
std::vector<std::size_t> plan_sections(const std::vector<Definition>& definitions,
                                       double section_cost = kSectionCost);

// The lines that open and close section k.
std::string section_begin(std::size_t k);
std::string section_end(std::size_t k);

// How many sections generated code has: 1 when it has none.
std::size_t section_count(std::string_view cpp);

}  // namespace dyson::compiler::codegen
