#include "cli/sweep/results_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>

#include "runtime/output/number_text.hpp"

namespace dyson::cli::sweep {
namespace {

constexpr const char* kResultColumns[] = {"status", "exit_status", "iterations", "first_success",
                                          "falls",  "simulated_s", "wall_s"};

std::string system_error(const std::string& what) {
  return fmt::format("{}: {}", what, std::strerror(errno));
}

void write_all(int fd, std::string_view text, const std::filesystem::path& path) {
  while (!text.empty()) {
    const ssize_t written = ::write(fd, text.data(), text.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw ResultsError(system_error("cannot write '" + path.string() + "'"));
    text.remove_prefix(static_cast<std::size_t>(written));
  }
}

template <class Integer>
Integer parse_integer(std::string_view text, const char* column) {
  Integer value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw ResultsError(fmt::format("{} '{}' is not an integer", column, text));
  }
  return value;
}

double parse_number(std::string_view text, const char* column) {
  const auto value = runtime::output::parse_finite_double(text);
  if (!value) throw ResultsError(fmt::format("{} '{}' is not a number", column, text));
  return *value;
}

std::string join(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += csv_field(fields[i]);
  }
  return line;
}

}  // namespace

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::optional<std::vector<std::string>> split_csv(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) return std::nullopt;
  return fields;
}

std::string ResultsLayout::header() const {
  std::vector<std::string> columns{"cell"};
  columns.insert(columns.end(), grids.begin(), grids.end());
  columns.insert(columns.end(), std::begin(kResultColumns), std::end(kResultColumns));
  columns.insert(columns.end(), summary_signals.begin(), summary_signals.end());
  columns.emplace_back("message");
  return join(columns) + '\n';
}

std::string ResultsLayout::row(const CellResult& r) const {
  std::vector<std::string> fields{std::to_string(r.cell)};
  fields.insert(fields.end(), r.values.begin(), r.values.end());
  fields.push_back(r.status);
  fields.push_back(std::to_string(r.exit_status));
  fields.push_back(std::to_string(r.iterations));
  fields.push_back(r.first_success ? std::to_string(*r.first_success) : std::string());
  fields.push_back(std::to_string(r.falls));
  fields.push_back(runtime::output::format_double(r.simulated_seconds));
  fields.push_back(fmt::format("{:.3f}", r.wall_seconds));
  fields.insert(fields.end(), r.final_values.begin(), r.final_values.end());
  // One row, one line: a message's line breaks become "; ".
  std::string message = r.message;
  for (std::size_t at; (at = message.find('\n')) != std::string::npos;) {
    message.replace(at, 1, "; ");
  }
  fields.push_back(message);
  return join(fields) + '\n';
}

CellResult ResultsLayout::parse_row(std::string_view line) const {
  const auto fields = split_csv(line);
  const std::size_t expected =
      1 + grids.size() + std::size(kResultColumns) + summary_signals.size() + 1;
  if (!fields || fields->size() != expected) {
    throw ResultsError(
        fmt::format("expected {} fields, found {}", expected, fields ? fields->size() : 0));
  }
  const auto& f = *fields;
  CellResult r;
  std::size_t i = 0;
  r.cell = parse_integer<std::size_t>(f[i++], "cell");
  r.values.assign(f.begin() + 1, f.begin() + 1 + static_cast<std::ptrdiff_t>(grids.size()));
  i += grids.size();
  r.status = f[i++];
  if (r.status != "ok" && r.status != "error" && r.status != "crashed") {
    throw ResultsError(fmt::format("status '{}' is not ok, error or crashed", r.status));
  }
  r.exit_status = parse_integer<int>(f[i++], "exit_status");
  r.iterations = parse_integer<std::int64_t>(f[i++], "iterations");
  if (!f[i].empty()) r.first_success = parse_integer<std::int64_t>(f[i], "first_success");
  ++i;
  r.falls = parse_integer<std::int64_t>(f[i++], "falls");
  r.simulated_seconds = parse_number(f[i++], "simulated_s");
  r.wall_seconds = parse_number(f[i++], "wall_s");
  r.final_values.assign(f.begin() + static_cast<std::ptrdiff_t>(i),
                        f.begin() + static_cast<std::ptrdiff_t>(i + summary_signals.size()));
  r.message = f.back();
  return r;
}

std::vector<CellResult> read_results(const std::filesystem::path& path,
                                     const ResultsLayout& layout) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ResultsError(fmt::format("{}: cannot open the file", path.string()));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<CellResult> results;
  std::size_t at = 0;
  for (std::size_t line_number = 1;; ++line_number) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // the end, or a row cut short
    const std::string_view line(text.data() + at, end - at);
    if (line_number == 1) {
      if (std::string(line) + '\n' != layout.header()) {
        throw ResultsError(fmt::format(
            "{}:1: error: the header is not this sweep's (another sweep's results?)\n"
            "  found:    {}\n  expected: {}",
            path.string(), line, layout.header().substr(0, layout.header().size() - 1)));
      }
    } else {
      try {
        results.push_back(layout.parse_row(line));
      } catch (const ResultsError& e) {
        throw ResultsError(fmt::format("{}:{}: error: {}", path.string(), line_number, e.what()));
      }
    }
    at = end + 1;
  }
  // A file whose header is cut short (a full disk when the sweep began) is not one to append to.
  if (at == 0) {
    throw ResultsError(
        fmt::format("{}: error: no header (the file is empty or cut short)", path.string()));
  }
  return results;
}

ResultsFile::ResultsFile(std::filesystem::path path, ResultsLayout layout, bool resume)
    : path_(std::move(path)), layout_(std::move(layout)) {
  if (resume) {
    // Cut off a row cut short, so that the next row starts on a line of its own.
    std::ifstream in(path_, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    std::error_code error;
    if (complete < text.size()) std::filesystem::resize_file(path_, complete, error);
    if (error) {
      throw ResultsError(
          fmt::format("cannot cut the last row of '{}': {}", path_.string(), error.message()));
    }
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC | (resume ? 0 : O_CREAT | O_EXCL),
               0644);
  if (fd_ < 0) throw ResultsError(system_error("cannot open '" + path_.string() + "'"));
  if (!resume) {
    write_all(fd_, layout_.header(), path_);
    if (::fsync(fd_) != 0) throw ResultsError(system_error("cannot sync '" + path_.string() + "'"));
  }
}

ResultsFile::~ResultsFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsFile::append(const CellResult& result) {
  if (fd_ < 0) throw ResultsError("'" + path_.string() + "' was rewritten: no more rows go to it");
  // One write: O_APPEND puts it whole at the end.
  write_all(fd_, layout_.row(result), path_);
  if (::fsync(fd_) != 0) throw ResultsError(system_error("cannot sync '" + path_.string() + "'"));
}

void ResultsFile::rewrite_sorted(std::vector<CellResult> results) {
  std::sort(results.begin(), results.end(),
            [](const CellResult& a, const CellResult& b) { return a.cell < b.cell; });
  std::string text = layout_.header();
  for (const CellResult& r : results) text += layout_.row(r);
  const std::filesystem::path partial = path_.string() + ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw ResultsError(system_error("cannot write '" + partial.string() + "'"));
  try {
    write_all(fd, text, partial);
    if (::fsync(fd) != 0)
      throw ResultsError(system_error("cannot sync '" + partial.string() + "'"));
  } catch (...) {
    ::close(fd);
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  ::close(fd);
  if (std::rename(partial.c_str(), path_.c_str()) != 0) {
    throw ResultsError(system_error("cannot rename '" + partial.string() + "'"));
  }
  ::close(fd_);  // the file open for appending is the one just replaced
  fd_ = -1;
}

}  // namespace dyson::cli::sweep
