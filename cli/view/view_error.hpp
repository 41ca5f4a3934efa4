// What goes wrong while showing a recording (a missing viewer bundle, a browser or encoder that
// fails): a user-facing error, printed as "error: ..." with exit status 1.
#pragma once

#include <stdexcept>

namespace dyson::cli::view {

class ViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dyson::cli::view
