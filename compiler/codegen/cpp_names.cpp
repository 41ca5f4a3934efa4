#include "compiler/codegen/cpp_names.hpp"

#include <set>

namespace dyson::compiler::codegen {

namespace {
const std::set<std::string, std::less<>>& reserved() {
  static const std::set<std::string, std::less<>> words{
      // C++20 keywords and alternative tokens
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break",
      "case", "catch", "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept",
      "const", "consteval", "constexpr", "constinit", "const_cast", "continue", "co_await",
      "co_return", "co_yield", "decltype", "default", "delete", "do", "double", "dynamic_cast",
      "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto",
      "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
      "reinterpret_cast", "requires", "return", "short", "signed", "sizeof", "static",
      "static_assert", "static_cast", "struct", "switch", "template", "this", "thread_local",
      "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using",
      "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq",
      // names the generated class and its file already use
      "name", "bind_parameters", "num_states", "initial_state", "state_names", "plant",
      "initial_plant_state", "evaluate", "derivatives", "signals", "std", "dyson", "SignalInfo",
      "SignalType", "kPlant", "kPlantModel", "kNames", "dyson_make_network", "Network", "reset",
      "update"};
  return words;
}
}  // namespace

std::string CppNames::mangle(const std::string& dnd_name) {
  std::string out;
  for (char c : dnd_name) {
    // A vector's element `v[2]` is `v__2`: DND names cannot contain "__" or start with a digit.
    if (c == '.' || c == '[') {
      out += "__";
    } else if (c == ']') {
      continue;
    } else {
      out += c;
    }
  }
  if (reserved().count(out)) out += '_';
  return out;
}

CppNames::CppNames(const ir::Network& network) {
  class_name_ = mangle(network.name);
  std::set<std::string> used{class_name_};
  auto unique = [&used](std::string n) {
    while (!used.insert(n).second) n += '_';
    return n;
  };
  for (const auto& p : network.parameters) parameters_.push_back(unique(mangle(p.name)));
  for (const auto& s : network.signals) signals_.push_back(unique(mangle(s.name)));
  for (const auto& d : network.discrete_states) discrete_.push_back(unique(mangle(d.name)));
}

}  // namespace dyson::compiler::codegen
