#include "cli/sweep/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "runtime/output/number_text.hpp"

namespace dyson::cli::sweep {
namespace {

using runtime::output::parse_finite_double;

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  while (true) {
    const std::size_t at = text.find(separator);
    parts.push_back(text.substr(0, at));
    if (at == std::string_view::npos) return parts;
    text.remove_prefix(at + 1);
  }
}

// Digits after the decimal point of a plain decimal ("0.015": 3), or -1 for exponent notation.
int decimals(std::string_view number) {
  if (number.find_first_of("eE") != std::string_view::npos) return -1;
  const std::size_t point = number.find('.');
  return point == std::string_view::npos ? 0 : static_cast<int>(number.size() - point - 1);
}

std::vector<std::string> range_values(std::string_view grid, std::string_view spec) {
  const auto parts = split(spec, ':');
  const char* names[] = {"FROM", "TO", "STEP"};
  double numbers[3] = {};
  for (int i = 0; i < 3; ++i) {
    const auto number = parse_finite_double(parts[static_cast<std::size_t>(i)]);
    if (!number) {
      throw GridError(fmt::format("--grid {}: {} '{}' of FROM:TO:STEP is not a finite number", grid,
                                  names[i], parts[static_cast<std::size_t>(i)]));
    }
    numbers[i] = *number;
  }
  const auto [from, to, step] = numbers;
  if (step == 0.0 || (to - from) / step < 0.0) {
    throw GridError(fmt::format("--grid {}: STEP {} does not lead from {} to {}", grid, parts[2],
                                parts[0], parts[1]));
  }
  // The last value within rounding of TO counts: 0:1:0.1 has 11 values, not 10.
  const double steps = std::floor((to - from) / step * (1.0 + 1e-12) + 1e-9);
  if (!(steps < static_cast<double>(kCellLimit))) {
    throw GridError(fmt::format("--grid {}: {} gives more than {} values", grid, spec, kCellLimit));
  }
  const int places = std::max(decimals(parts[0]), decimals(parts[2]));
  std::vector<std::string> values;
  for (std::size_t i = 0; i <= static_cast<std::size_t>(steps); ++i) {
    const double value = from + static_cast<double>(i) * step;
    values.push_back(places < 0 ? runtime::output::format_double(value)
                                : fmt::format("{:.{}f}", value, places));
    if (values.back().find_first_not_of("-0.") == std::string::npos) {
      values.back() = places <= 0 ? "0" : fmt::format("{:.{}f}", 0.0, places);  // not "-0.00"
    }
  }
  return values;
}

// Parameter names are DND paths ("learn.seed", "gains[2]"); checking them here keeps them plain
// text in sweep.csv's header and in the table's gnuplot script.
bool is_parameter_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '[' || c == ']';
  });
}

}  // namespace

Grid parse_grid(std::string_view text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw GridError(fmt::format("--grid '{}': expected NAME=V1,V2,... or NAME=FROM:TO:STEP", text));
  }
  Grid grid{std::string(text.substr(0, equals)), {}};
  if (!is_parameter_name(grid.name)) {
    throw GridError(fmt::format("--grid '{}': '{}' is not a parameter name", text, grid.name));
  }
  const std::string_view spec = text.substr(equals + 1);
  if (spec.find(',') == std::string_view::npos && std::count(spec.begin(), spec.end(), ':') == 2) {
    grid.values = range_values(grid.name, spec);
    return grid;
  }
  for (const std::string_view value : split(spec, ',')) {
    // Parameters are numbers (`--set` takes nothing else): say so now, not in every cell.
    if (!parse_finite_double(value)) {
      throw GridError(
          fmt::format("--grid {}: value '{}' is not a finite number", grid.name, value));
    }
    grid.values.emplace_back(value);
  }
  if (grid.values.size() > kCellLimit) {
    throw GridError(fmt::format("--grid {}: more than {} values", grid.name, kCellLimit));
  }
  return grid;
}

Cells::Cells(std::vector<Grid> grids) : grids_(std::move(grids)) {
  std::set<std::string> names;
  for (const Grid& grid : grids_) {
    if (!names.insert(grid.name).second) {
      throw GridError(fmt::format("--grid {} is given twice", grid.name));
    }
    if (grid.values.empty()) throw GridError(fmt::format("--grid {} has no values", grid.name));
    if (grid.values.size() > kCellLimit / count_) {
      throw GridError(fmt::format("the grids' product has more than {} cells", kCellLimit));
    }
    count_ *= grid.values.size();
  }
}

std::vector<std::string> Cells::values(std::size_t number) const {
  std::vector<std::string> values(grids_.size());
  std::size_t rest = number - 1;
  for (std::size_t g = grids_.size(); g-- > 0;) {
    values[g] = grids_[g].values[rest % grids_[g].values.size()];
    rest /= grids_[g].values.size();
  }
  return values;
}

}  // namespace dyson::cli::sweep
