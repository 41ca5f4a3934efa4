#include "compiler/diagnostics.hpp"

#include <ostream>

namespace dyson::compiler {

void Diagnostics::error(SourceLocation where, std::string message) {
  diagnostics_.push_back({Severity::error, where, std::move(message)});
  ++error_count_;
}

void Diagnostics::warning(SourceLocation where, std::string message) {
  diagnostics_.push_back({Severity::warning, where, std::move(message)});
}

void Diagnostics::note(SourceLocation where, std::string message) {
  diagnostics_.push_back({Severity::note, where, std::move(message)});
}

namespace {
const char* severity_name(Severity s) {
  switch (s) {
    case Severity::error: return "error";
    case Severity::warning: return "warning";
    case Severity::note: return "note";
  }
  return "error";
}
}  // namespace

std::string format_diagnostic(const Diagnostic& d) {
  std::string out = d.location.valid() ? d.location.to_string() + ": " : std::string("dyson: ");
  out += severity_name(d.severity);
  out += ": ";
  out += d.message;
  out += '\n';
  if (d.location.valid()) {
    const std::string_view line = d.location.file->line_text(d.location.line);
    out.append(line);
    out += '\n';
    // Keep tabs so that the caret lines up under the source as the terminal shows it.
    for (int i = 1; i < d.location.column && static_cast<std::size_t>(i - 1) < line.size(); ++i) {
      out += line[static_cast<std::size_t>(i - 1)] == '\t' ? '\t' : ' ';
    }
    out += "^\n";
  }
  return out;
}

void Diagnostics::print(std::ostream& out) const {
  for (const auto& d : diagnostics_) out << format_diagnostic(d);
}

}  // namespace dyson::compiler
