// The error a model loader throws for a bad robot description (a user error, not a Dyson bug).
// The message starts with the source name: "<source>: error: <where>: <what>".
#pragma once

#include <stdexcept>
#include <string>

namespace dyson::dynamics {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dyson::dynamics
