// C++ names for a flat network's parameters, signals, discrete states and FOX units, built only
// from [A-Za-z0-9_] whatever the name holds (URDF joint names reach here as parameter names).
//
// A name DND can spell (parts of letters, digits and single inner '_', starting with a letter,
// joined by '.', with `[n]` element indices) reads as itself, '.' and '[' spelt "__" and ']'
// dropped: `hold.force` -> `hold__force`, `v[2]` -> `v__2`. Any other name (`arm.left-knee.q0`,
// `_x`, a URDF name holding quotes or newlines) is escaped: letters and digits stay, '.' is
// "__", every other byte "_hh" (two lowercase hex digits; so is a leading digit), and "___" is
// appended. Readable spellings never contain "___", so the two kinds never meet, and each is
// decodable, so different names never get the same spelling. A spelling that is a C++ keyword,
// a macro of the headers generated code includes, or a name the generated code uses itself gets
// '_' appended until it is free (the names already taken included).
#pragma once

#include "compiler/ir/network.hpp"

#include <set>
#include <string>
#include <vector>

namespace dyson::compiler::codegen {

class CppNames {
 public:
  explicit CppNames(const ir::Network& network);

  const std::string& class_name() const { return class_name_; }
  const std::string& parameter(int i) const { return parameters_[static_cast<std::size_t>(i)]; }
  const std::string& signal(int i) const { return signals_[static_cast<std::size_t>(i)]; }
  const std::string& discrete(int i) const { return discrete_[static_cast<std::size_t>(i)]; }
  // The members of FOX unit i: the unit and the array of its inputs.
  const std::string& fox_unit(int i) const { return fox_units_[static_cast<std::size_t>(i)]; }
  const std::string& fox_inputs(int i) const { return fox_inputs_[static_cast<std::size_t>(i)]; }

  // The spelling of a name before reserved words and collisions are avoided.
  static std::string mangle(const std::string& name);

 private:
  std::string unique(const std::string& name);

  std::set<std::string> used_;
  std::string class_name_;
  std::vector<std::string> parameters_;
  std::vector<std::string> signals_;
  std::vector<std::string> discrete_;
  std::vector<std::string> fox_units_;
  std::vector<std::string> fox_inputs_;
};

}  // namespace dyson::compiler::codegen
