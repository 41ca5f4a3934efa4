// Cheap size checks for the algorithms' vector arguments: a wrong size throws
// std::invalid_argument naming the function, the argument and both sizes. The message is only
// built on failure, so the check costs one comparison per argument.
#pragma once

#include <Eigen/Core>

namespace dyson::dynamics {

void throw_size_mismatch(const char* function, const char* argument, Eigen::Index actual,
                         Eigen::Index expected);

inline void check_size(const char* function, const char* argument, Eigen::Index actual,
                       Eigen::Index expected) {
  if (actual != expected) throw_size_mismatch(function, argument, actual, expected);
}

}  // namespace dyson::dynamics
