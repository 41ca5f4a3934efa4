#include "dynamics/argument_check.hpp"

#include <stdexcept>
#include <string>

namespace dyson::dynamics {

void throw_size_mismatch(const char* function, const char* argument, Eigen::Index actual,
                         Eigen::Index expected) {
  throw std::invalid_argument(std::string(function) + ": argument '" + argument + "' has size " +
                              std::to_string(actual) + ", the model needs " +
                              std::to_string(expected));
}

}  // namespace dyson::dynamics
