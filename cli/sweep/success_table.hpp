// What a sweep's results say at a glance: per value of the grids that are not replicates (a
// replicate grid, such as a seed, is what the rate is taken over), how many cells learned, the
// success rate with its Wilson 95% interval, the median iteration of the first success, and the
// mean iteration's simulated duration. As
// text for stdout, as CSV (DIR/table.csv) and as a gnuplot picture (DIR/table.png).
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep/grid.hpp"
#include "cli/sweep/results_file.hpp"

namespace dyson::cli::sweep {

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

// The Wilson score interval of `successes` in `trials` at z = 1.96 (95%); [0, 1] for no trials.
Interval wilson_interval(std::size_t successes, std::size_t trials);

struct TableRow {
  std::vector<std::string> values;  // one per non-replicate grid
  std::size_t cells = 0;            // results in this row
  std::size_t learned = 0;          // of those, with a first success
  std::size_t failed_runs = 0;      // of those, status error or crashed
  Interval interval;
  std::optional<double> median_first_success;
  // Simulated seconds per iteration over the row's cells (0 when none ran an iteration): how
  // far a training got, when too few cells learn for the rate to tell rows apart.
  double mean_iteration_seconds = 0.0;
};

struct SuccessTable {
  std::vector<std::string> columns;  // the non-replicate grids
  std::vector<TableRow> rows;        // in the grids' order
};

// Grids named in `replicates` are aggregated over; the rest make the rows.
SuccessTable success_table(const std::vector<Grid>& grids,
                           const std::vector<std::string>& replicates,
                           const std::vector<CellResult>& results);

void print_table(const SuccessTable& table, std::ostream& out);
// Writes DIR/table.csv.
void write_table_csv(const SuccessTable& table, const std::filesystem::path& path);
// Draws DIR/table.png from DIR/table.csv with gnuplot: the rates with their intervals (the script
// beside them, DIR/table.gnuplot). Returns false, writing why to `errors`, when gnuplot is
// missing or fails.
bool draw_table(const SuccessTable& table, const std::filesystem::path& directory,
                std::ostream& errors);

}  // namespace dyson::cli::sweep
