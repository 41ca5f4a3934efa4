// Diagnostics: what is wrong with the user's DND, located, and printed the way compilers do.
//
// User errors (bad DND) are collected here and reported as `file:line:col: error: message`, then
// the source line and a caret. Internal errors (a bug in Dyson) are `InternalError` exceptions:
// they take a different path and say so.
#pragma once

#include "compiler/source.hpp"

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace dyson::compiler {

enum class Severity { error, warning, note };

struct Diagnostic {
  Severity severity;
  SourceLocation location;
  std::string message;
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string message);
  void warning(SourceLocation where, std::string message);
  // A note belongs to the diagnostic before it ("the cycle passes through ...").
  void note(SourceLocation where, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return diagnostics_; }

  // Prints every diagnostic with its source line and caret.
  void print(std::ostream& out) const;

 private:
  std::vector<Diagnostic> diagnostics_;
  int error_count_ = 0;
};

std::string format_diagnostic(const Diagnostic& d);

// A bug in Dyson, never a problem with the user's input.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what)
      : std::logic_error("internal compiler error: " + what) {}
};

}  // namespace dyson::compiler
