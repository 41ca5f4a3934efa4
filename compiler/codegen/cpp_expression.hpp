// Prints IR expressions as C++ with the fewest parentheses that keep the meaning.
#pragma once

#include "compiler/codegen/cpp_names.hpp"
#include "compiler/ir/expr.hpp"

#include <string>
#include <unordered_map>

namespace dyson::compiler::codegen {

// Shortest text that reads back as exactly `value`, always a double literal ("2.0", "0.001").
std::string cpp_real_literal(double value);

class CppExpression {
 public:
  explicit CppExpression(const CppNames& names) : names_(names) {}
  void set_plant(const ir::Plant* plant) { plant_ = plant; }
  // The comparisons that are zero crossings, by node, each with its index: printed as
  // `dyson::runtime::crossing(crossing_[k], a > b)`, so that an event can force their value
  // (runtime/network.hpp, set_crossing_directions).
  void set_crossings(const std::unordered_map<const ir::Expr*, int>* crossings) {
    crossings_ = crossings;
  }

  std::string emit(const ir::Expr& e) const;

 private:
  // `e` with the subtrees in `names` (not `e` itself) printed as those names.
  std::string emit_tree(const ir::Expr& e,
                        const std::unordered_map<const ir::Expr*, std::string>& names) const;
  std::string emit_ref(const ir::Expr& e) const;

  const CppNames& names_;
  const ir::Plant* plant_ = nullptr;
  const std::unordered_map<const ir::Expr*, int>* crossings_ = nullptr;
};

}  // namespace dyson::compiler::codegen
