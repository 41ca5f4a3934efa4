// The one exception type for a user's mistake at run time: a bad option, an unknown parameter or
// signal, an unwritable trace, a state that blew up. `main` prints it as `error: message` and
// exits 1; anything else escaping is a bug in Dyson and is reported as an internal error.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace dyson::runtime {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run stopped by a signal (SIGINT, SIGTERM: simulation/stop_request.hpp) between two steps.
// `main` exits with 128 + the signal's number, as a shell reports a process the signal killed.
class RunStopped : public RunError {
 public:
  RunStopped(int signal, const std::string& message) : RunError(message), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Rethrows the exception being handled with `note` appended to its message when it is a
// RunError (of the same type: a RunStopped stays one); any other exception unchanged. Callers on
// the way out of a failed run add what they kept ("; trace up to t = 3.48 s kept in ...").
[[noreturn]] inline void rethrow_with_note(std::string_view note) {
  try {
    throw;
  } catch (const RunStopped& e) {
    throw RunStopped(e.signal(), e.what() + std::string(note));
  } catch (const RunError& e) {
    throw RunError(e.what() + std::string(note));
  }
}

}  // namespace dyson::runtime
