// Parameter values from the command line (`--set NAME=VALUE`), handed to the network's
// `bind_parameters()`. It also records every parameter the network asks for, which is what lets
// it reject an override that names no parameter (with the nearest names) and list the defaults.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/network.hpp"

namespace dyson::runtime::simulation {

class ParameterOverrides final : public ParameterSource {
 public:
  // A parameter the network asked for, and the value it got.
  struct Parameter {
    std::string name;
    double default_value;
    double value;
  };

  // Parses "NAME=VALUE" strings. Throws RunError on a missing '=', an empty name, a value that is
  // not a finite number, or the same name set twice.
  explicit ParameterOverrides(std::span<const std::string> assignments);

  // The override for `qualified_name` if there is one, else `default_value`; records the request.
  double real(std::string_view qualified_name, double default_value) override;

  // Call after `bind_parameters()`: throws RunError naming every override the network never asked
  // for, with the nearest known names.
  void check_all_used() const;

  // Every parameter the network asked for, in the order it asked.
  std::span<const Parameter> parameters() const { return parameters_; }

 private:
  struct Override {
    std::string name;
    double value;
    bool used = false;
  };
  std::vector<Override> overrides_;
  std::vector<Parameter> parameters_;
};

}  // namespace dyson::runtime::simulation
