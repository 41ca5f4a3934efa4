// The one exception type for a user's mistake at run time: a bad option, an unknown parameter or
// signal, an unwritable trace, a state that blew up. `main` prints it as `error: message` and
// exits 1; anything else escaping is a bug in Dyson and is reported as an internal error.
#pragma once

#include <stdexcept>

namespace dyson::runtime {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dyson::runtime
