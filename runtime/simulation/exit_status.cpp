#include "runtime/simulation/exit_status.hpp"

#include <cstdio>
#include <exception>
#include <iostream>
#include <string_view>

#include "dynamics/model_error.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::simulation {

namespace {

// Error output with stdio only: it cannot throw (fmt::print throws when stderr is closed), so a
// message printed in a handler never becomes an exception escaping main.
void print_line(std::string_view prefix, std::string_view text) {
  std::fwrite(prefix.data(), 1, prefix.size(), stderr);
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fputc('\n', stderr);
}

// One "error: " per line, so that a message listing several problems reads as several errors;
// a line that is a note (run_command's hint after a state that blew up) is printed as it is.
void print_error(std::string_view message) {
  while (true) {
    const std::size_t newline = message.find('\n');
    const std::string_view line = message.substr(0, newline);
    print_line(line.starts_with("note: ") ? "" : "error: ", line);
    if (newline == std::string_view::npos) break;
    message.remove_prefix(newline + 1);
  }
}

void flush_output() noexcept {
  try {
    std::cout.flush();
  } catch (...) {
  }
}

}  // namespace

int exit_status_of(const std::function<int()>& body, const std::string& activity) noexcept {
  try {
    return body();
  } catch (const RunStopped& e) {
    flush_output();
    print_error(e.what());
    return 128 + e.signal();
  } catch (const RunError& e) {
    flush_output();
    print_error(e.what());
    return 1;
  } catch (const dyson::dynamics::ModelError& e) {
    // Its message already reads "<source>: error: ...".
    print_line("", e.what());
    return 1;
  } catch (const std::exception& e) {
    print_line("internal error while " + activity + ": ", e.what());
    return 2;
  } catch (...) {
    print_line("internal error while " + activity + ": ", "an unknown exception");
    return 2;
  }
}

}  // namespace dyson::runtime::simulation
