#include "compiler/codegen/cpp_names.hpp"

#include "compiler/generated_code_macros.hpp"

#include <string_view>

namespace dyson::compiler::codegen {

namespace {

const std::set<std::string, std::less<>>& reserved() {
  static const std::set<std::string, std::less<>> words = [] {
    std::set<std::string, std::less<>> w{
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
        // GNU spellings g++ accepts as keywords in any mode
        "typeof", "asm", "restrict",
        // names the generated class and its file use themselves
        "name", "bind_parameters", "num_states", "initial_state", "state_names", "plant",
        "initial_plant_state", "evaluate", "derivatives", "signals", "std", "dyson", "SignalInfo",
        "SignalType", "kPlant", "kPlantModel", "kTerrain", "kMeasurements", "kNames", "kReal",
        "kBool", "kEntries", "Entry", "dyson_make_network", "dyson_generated", "Network", "reset",
        "update", "set_control_period", "learners", "learners_", "control_period_", "signals_",
        "started_", "changed_", "next_", "config_", "t_", "x_", "q_", "v_", "io_", "p_", "dxdt_",
        "periodic_"};
    // And every macro the generated code's includes define (`errno`, `M_PI`, `assert`, ...),
    // listed at build time by the C++ compiler that builds simulators (macro_names.cmake).
    w.insert(kGeneratedCodeMacros.begin(), kGeneratedCodeMacros.end());
    return w;
  }();
  return words;
}

// The member functions large bodies are split into (cpp_emitter.cpp).
bool is_part_name(std::string_view name) {
  const auto at = name.rfind("_part");
  if (at == std::string_view::npos || at + 5 == name.size()) return false;
  return name.find_first_not_of("0123456789", at + 5) == std::string_view::npos;
}

bool letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool digit(char c) {
  return c >= '0' && c <= '9';
}

// A name DND can spell: identifiers (a letter, then letters, digits and single inner '_'),
// each followed by any number of `[digits]`, joined by '.'.
bool spellable(std::string_view name) {
  std::size_t i = 0;
  while (true) {
    if (i >= name.size() || !letter(name[i])) return false;
    for (++i; i < name.size() && name[i] != '.' && name[i] != '['; ++i) {
      const char c = name[i];
      if (c == '_') {
        if (i + 1 >= name.size() || name[i + 1] == '_' || name[i + 1] == '.' || name[i + 1] == '[')
          return false;
      } else if (!letter(c) && !digit(c)) {
        return false;
      }
    }
    while (i < name.size() && name[i] == '[') {
      const std::size_t first = ++i;
      while (i < name.size() && digit(name[i])) ++i;
      if (i == first || i >= name.size() || name[i] != ']') return false;
      ++i;
    }
    if (i == name.size()) return true;
    if (name[i] != '.') return false;
    ++i;
  }
}

std::string readable(std::string_view name) {
  std::string out;
  for (char c : name) {
    if (c == '.' || c == '[') {
      out += "__";
    } else if (c != ']') {
      out += c;
    }
  }
  return out;
}

std::string escaped(std::string_view name) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (letter(name[i]) || (digit(name[i]) && i > 0)) {
      out += name[i];
    } else if (c == '.' && i > 0) {
      out += "__";
    } else {
      out += '_';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out + "___";
}

}  // namespace

std::string CppNames::mangle(const std::string& name) {
  return spellable(name) ? readable(name) : escaped(name);
}

std::string CppNames::unique(const std::string& name) {
  std::string n = name;
  auto taken = [&] {
    if (reserved().count(n) || is_part_name(n) || used_.count(n)) return true;
    // The structs of fields the class derives from (cpp_fields.cpp): CLASSFields_, CLASSFields0_.
    if (n.size() >= class_name_.size() + 7 && n.compare(0, class_name_.size(), class_name_) == 0 &&
        n.compare(class_name_.size(), 6, "Fields") == 0 && n.back() == '_') {
      return true;
    }
    return false;
  };
  while (taken()) n += '_';
  used_.insert(n);
  return n;
}

CppNames::CppNames(const ir::Network& network) {
  class_name_ = unique(mangle(network.name));
  for (const auto& p : network.parameters) parameters_.push_back(unique(mangle(p.name)));
  for (const auto& s : network.signals) signals_.push_back(unique(mangle(s.name)));
  for (const auto& d : network.discrete_states) discrete_.push_back(unique(mangle(d.name)));
  for (const auto& f : network.foxes) {
    fox_units_.push_back(unique(mangle(f.name + ".unit")));
    fox_inputs_.push_back(unique(mangle(f.name + ".inputs")));
  }
}

}  // namespace dyson::compiler::codegen
