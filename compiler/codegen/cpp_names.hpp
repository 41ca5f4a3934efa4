// C++ names for a flat network's parameters and signals: the DND names, with '.' spelt "__"
// (DND names cannot contain "__" or end in '_', so the spelling is unambiguous) and a trailing
// '_' where a name would collide with a C++ keyword or a member of runtime::Network.
#pragma once

#include "compiler/ir/network.hpp"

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

  static std::string mangle(const std::string& dnd_name);

 private:
  std::string class_name_;
  std::vector<std::string> parameters_;
  std::vector<std::string> signals_;
  std::vector<std::string> discrete_;
};

}  // namespace dyson::compiler::codegen
