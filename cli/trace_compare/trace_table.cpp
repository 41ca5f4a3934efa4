#include "cli/trace_compare/trace_table.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <string_view>

namespace dyson::cli::trace_compare {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// Splits at commas into `fields` (reused from row to row: no allocation per row).
void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  for (;;) {
    const auto comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace

const std::vector<double>* TraceTable::signal(const std::string& name) const {
  for (std::size_t c = 0; c < signal_names.size(); ++c) {
    if (signal_names[c] == name) return &signals[c];
  }
  return nullptr;
}

std::vector<IterationRows> TraceTable::iterations() const {
  if (!has_iteration) return {IterationRows{0.0, 0, time.size()}};
  std::vector<IterationRows> rows;
  for (std::size_t r = 0; r < time.size(); ++r) {
    if (rows.empty() || iteration[r] != rows.back().iteration) {
      rows.push_back(IterationRows{iteration[r], r, r});
    }
    rows.back().end = r + 1;
  }
  return rows;
}

TraceTable read_trace_table(const std::filesystem::path& path) {
  TraceTable table;
  table.path = path.string();
  const auto error = [&](std::size_t line, const std::string& message) {
    return TraceTableError(line == 0 ? fmt::format("{}: error: {}", table.path, message)
                                     : fmt::format("{}:{}: error: {}", table.path, line, message));
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw error(0, fmt::format("cannot read the trace: {}", std::strerror(errno)));

  std::string line;
  std::vector<std::string_view> fields;
  if (!std::getline(in, line) || trim(line).empty()) {
    throw error(1, "no header (expected `time,<signal>,...`)");
  }
  split(line, fields);
  const std::size_t time_column = !fields.empty() && fields[0] == "iteration" ? 1 : 0;
  table.has_iteration = time_column == 1;
  if (fields.size() <= time_column || fields[time_column] != "time") {
    throw error(1,
                "the header does not start with a `time` column (expected "
                "`time,<signal>,...` or `iteration,time,<signal>,...`)");
  }
  std::set<std::string_view> seen;
  for (std::size_t c = time_column + 1; c < fields.size(); ++c) {
    if (fields[c].empty()) throw error(1, fmt::format("column {} has no name", c + 1));
    if (!seen.insert(fields[c]).second) {
      throw error(1, fmt::format("the column '{}' appears twice", fields[c]));
    }
    table.signal_names.emplace_back(fields[c]);
  }
  const std::vector<std::string> header(fields.begin(), fields.end());
  table.signals.resize(table.signal_names.size());

  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty() && in.peek() == std::ifstream::traits_type::eof()) break;
    split(line, fields);
    if (fields.size() != header.size()) {
      throw error(number,
                  fmt::format("{} fields, but the header has {}", fields.size(), header.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double value = 0.0;
      const auto field = fields[c];
      const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
        throw error(number,
                    fmt::format("'{}' in the column '{}' is not a number", field, header[c]));
      }
      if (c + 1 == time_column) {
        if (!table.iteration.empty() && value < table.iteration.back()) {
          throw error(number, fmt::format("the iteration {} is before the previous row's {}", field,
                                          table.iteration.back()));
        }
        table.iteration.push_back(value);
      } else if (c == time_column) {
        if (!std::isfinite(value))
          throw error(number, fmt::format("the time {} is not finite", field));
        const bool same_iteration =
            !table.has_iteration ||
            (table.iteration.size() >= 2 &&
             table.iteration[table.iteration.size() - 2] == table.iteration.back());
        if (!table.time.empty() && same_iteration && value < table.time.back()) {
          throw error(number, fmt::format("the time {} is before the previous row's {}", field,
                                          table.time.back()));
        }
        table.time.push_back(value);
      } else {
        table.signals[c - time_column - 1].push_back(value);
      }
    }
  }
  return table;
}

}  // namespace dyson::cli::trace_compare
