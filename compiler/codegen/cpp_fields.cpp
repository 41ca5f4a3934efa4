#include "compiler/codegen/cpp_fields.hpp"

#include "compiler/codegen/cpp_text.hpp"

#include <algorithm>

namespace dyson::compiler::codegen {

namespace {

std::size_t field_count(const ir::Network& network) {
  return network.parameters.size() + network.signals.size() + network.discrete_states.size();
}

}  // namespace

std::string cpp_type(ir::Type t) {
  return t == ir::Type::boolean ? "bool" : "double";
}

std::vector<std::string> field_struct_names(const ir::Network& network,
                                            const std::string& class_name) {
  const std::size_t structs = (field_count(network) + kFieldsPerStruct - 1) / kFieldsPerStruct;
  std::vector<std::string> result;
  for (std::size_t k = 0; k < structs; ++k) {
    result.push_back(class_name + "Fields" + (structs > 1 ? std::to_string(k) : std::string()) +
                     "_");
  }
  return result;
}

std::string field_structs(const ir::Network& network, const CppNames& names,
                          const std::vector<std::string>& struct_names) {
  // One line per field, a heading before the first of each kind.
  std::vector<std::string> fields;
  auto declare = [&](const char* heading, int i, ir::Type type, const std::string& name,
                     const SourceLocation& location) {
    fields.push_back((i == 0 ? std::string("  // ") + heading + "\n" : std::string()) + "  " +
                     cpp_type(type) + " " + name + ";  // " +
                     cpp_comment_text(location.line_string()) + "\n");
  };
  for (std::size_t i = 0; i < network.parameters.size(); ++i) {
    const auto& p = network.parameters[i];
    const int n = static_cast<int>(i);
    declare("Parameters", n, p.type, names.parameter(n), p.location);
  }
  for (std::size_t i = 0; i < network.signals.size(); ++i) {
    const auto& s = network.signals[i];
    const int n = static_cast<int>(i);
    declare("Signals", n, s.type, names.signal(n), s.location);
  }
  for (std::size_t i = 0; i < network.discrete_states.size(); ++i) {
    const auto& d = network.discrete_states[i];
    const int n = static_cast<int>(i);
    declare("Discrete states", n, d.type, names.discrete(n), d.location);
  }
  std::string out;
  if (!struct_names.empty()) {
    out += "// The network's parameters, signals and discrete states, zeroed when it is built";
    out += struct_names.size() > 1 ? " (in\n// structs of " + std::to_string(kFieldsPerStruct) +
                                         " fields: g++ parses a large class slowly).\n"
                                   : ".\n";
  }
  for (std::size_t k = 0; k < struct_names.size(); ++k) {
    out += "struct " + struct_names[k] + " {\n";
    const std::size_t end = std::min(fields.size(), (k + 1) * kFieldsPerStruct);
    for (std::size_t i = k * kFieldsPerStruct; i < end; ++i) out += fields[i];
    out += "};\n\n";
  }
  return out;
}

}  // namespace dyson::compiler::codegen
