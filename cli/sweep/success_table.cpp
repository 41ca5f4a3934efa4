#include "cli/sweep/success_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <ostream>

#include "compiler/driver/process.hpp"

namespace dyson::cli::sweep {
namespace {

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += separator;
    out += parts[i];
  }
  return out;
}

std::string median_text(const TableRow& row) {
  return row.median_first_success ? fmt::format("{:g}", *row.median_first_success) : "-";
}

}  // namespace

Interval wilson_interval(std::size_t successes, std::size_t trials) {
  if (trials == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;  // the normal's 97.5% quantile
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

SuccessTable success_table(const std::vector<Grid>& grids,
                           const std::vector<std::string>& replicates,
                           const std::vector<CellResult>& results) {
  SuccessTable table;
  std::vector<std::size_t> row_grids;
  for (std::size_t g = 0; g < grids.size(); ++g) {
    if (std::find(replicates.begin(), replicates.end(), grids[g].name) == replicates.end()) {
      row_grids.push_back(g);
      table.columns.push_back(grids[g].name);
    }
  }
  struct Accumulator {
    TableRow row;
    std::vector<double> firsts;
    double seconds = 0.0;
    double iterations = 0.0;
  };
  // Keyed by the positions of the row's values in their grids: the map holds the rows in the
  // grids' order, whatever order the results came in.
  std::map<std::vector<std::size_t>, Accumulator> rows;
  for (const CellResult& r : results) {
    std::vector<std::size_t> position;
    for (const std::size_t g : row_grids) {
      const auto& values = grids[g].values;
      position.push_back(static_cast<std::size_t>(
          std::find(values.begin(), values.end(), r.values[g]) - values.begin()));
    }
    Accumulator& a = rows[position];
    if (a.row.cells == 0) {
      for (const std::size_t g : row_grids) a.row.values.push_back(r.values[g]);
    }
    ++a.row.cells;
    a.row.failed_runs += r.status == "ok" ? 0 : 1;
    a.seconds += r.simulated_seconds;
    a.iterations += static_cast<double>(r.iterations);
    if (r.first_success) {
      ++a.row.learned;
      a.firsts.push_back(static_cast<double>(*r.first_success));
    }
  }
  for (auto& [position, a] : rows) {
    TableRow& row = a.row;
    row.interval = wilson_interval(row.learned, row.cells);
    if (a.iterations > 0) row.mean_iteration_seconds = a.seconds / a.iterations;
    if (!a.firsts.empty()) {
      std::vector<double>& f = a.firsts;
      std::sort(f.begin(), f.end());
      const std::size_t n = f.size();
      row.median_first_success = n % 2 == 1 ? f[n / 2] : (f[n / 2 - 1] + f[n / 2]) / 2;
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

void print_table(const SuccessTable& table, std::ostream& out) {
  std::vector<std::vector<std::string>> lines;
  std::vector<std::string> header = table.columns;
  if (header.empty()) header.emplace_back("all cells");
  for (const char* title : {"cells", "learned", "success", "95% interval", "median first", "failed",
                            "mean iteration"}) {
    header.emplace_back(title);
  }
  lines.push_back(header);
  for (const TableRow& row : table.rows) {
    std::vector<std::string> line = row.values;
    if (table.columns.empty()) line.emplace_back("");
    line.push_back(std::to_string(row.cells));
    line.push_back(std::to_string(row.learned));
    line.push_back(
        fmt::format("{:.2f}", static_cast<double>(row.learned) /
                                  static_cast<double>(std::max<std::size_t>(row.cells, 1))));
    line.push_back(fmt::format("[{:.2f}, {:.2f}]", row.interval.low, row.interval.high));
    line.push_back(median_text(row));
    line.push_back(std::to_string(row.failed_runs));
    line.push_back(fmt::format("{:.3g} s", row.mean_iteration_seconds));
    lines.push_back(std::move(line));
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& line : lines) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], line[c].size());
  }
  for (const auto& line : lines) {
    std::string text;
    for (std::size_t c = 0; c < line.size(); ++c) {
      text += fmt::format("{:<{}}", line[c], widths[c] + (c + 1 < line.size() ? 2 : 0));
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out << text << '\n';
  }
}

void write_table_csv(const SuccessTable& table, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  std::vector<std::string> header = table.columns;
  for (const char* column : {"cells", "learned", "rate", "low95", "high95", "median_first_success",
                             "failed_runs", "mean_iteration_s"}) {
    header.emplace_back(column);
  }
  out << join(header, ",") << '\n';
  for (const TableRow& row : table.rows) {
    std::vector<std::string> fields = row.values;
    fields.push_back(std::to_string(row.cells));
    fields.push_back(std::to_string(row.learned));
    fields.push_back(
        fmt::format("{:.6g}", static_cast<double>(row.learned) /
                                  static_cast<double>(std::max<std::size_t>(row.cells, 1))));
    fields.push_back(fmt::format("{:.6g}", row.interval.low));
    fields.push_back(fmt::format("{:.6g}", row.interval.high));
    fields.push_back(row.median_first_success ? fmt::format("{:g}", *row.median_first_success)
                                              : std::string());
    fields.push_back(std::to_string(row.failed_runs));
    fields.push_back(fmt::format("{:.6g}", row.mean_iteration_seconds));
    out << join(fields, ",") << '\n';
  }
}

bool draw_table(const SuccessTable& table, const std::filesystem::path& directory,
                std::ostream& errors) {
  const std::size_t k = table.columns.size();  // the CSV's columns: values..., cells, learned,
                                               // rate, low95, high95 (1-based: k + 3 ... k + 5)
  // A single numeric grid is an x axis; anything else is one labelled position per row.
  const bool numeric_x = k == 1;
  const std::string x = numeric_x ? "1" : "0";
  const std::string label = k == 0      ? "'all cells'"
                            : numeric_x ? fmt::format("'{}'", table.columns[0])
                                        : fmt::format("'{}'", join(table.columns, ", "));
  std::string labels;
  if (numeric_x) {
    // The tics are the grid's values as written (gnuplot's own would put 1.5 between the
    // values 1 and 2 of a grid of whole numbers), at their places on the axis.
    labels = ":xticlabels(strcol(1))";
  } else if (k > 0) {
    // Row labels from the CSV itself: values are data, never part of the script.
    std::vector<std::string> parts;
    for (std::size_t c = 1; c <= k; ++c) parts.push_back(fmt::format("strcol({})", c));
    labels = fmt::format(":xticlabels({})", join(parts, ".' '."));
  }
  // The median first success is an iteration: whole-number tics, about eight at most.
  double largest_median = 0.0;
  for (const TableRow& row : table.rows) {
    largest_median = std::max(largest_median, row.median_first_success.value_or(0.0));
  }
  const int median_step = std::max(1, static_cast<int>(std::ceil(largest_median / 8.0)));
  const std::filesystem::path script = directory / "table.gnuplot";
  const bool medians = std::any_of(table.rows.begin(), table.rows.end(), [](const TableRow& row) {
    return row.median_first_success.has_value();
  });
  {
    std::ofstream out(script, std::ios::binary | std::ios::trunc);
    out << "# Written by `dyson sweep`: the success rates of table.csv with their Wilson 95%\n"
           "# intervals. Run `gnuplot table.gnuplot` in this folder to draw table.png again.\n"
        << "set terminal pngcairo size 900,500 noenhanced\n"
        << "set output 'table.png'\n"
        << "set datafile separator ','\n"
        << "set key outside bottom center horizontal\nset grid\nset yrange [0:1.05]\nset offsets "
           "graph 0.05, graph 0.05\n"
        << "set xlabel " << label << "\n"
        << (k == 0 ? "set xrange [-1:1]\nset xtics ('all cells' 0)\n" : "")
        << (k > 1 ? "set xtics rotate by 45 right\n" : "")
        << "set ylabel 'cells that learned (rate, Wilson 95% interval)'\n"
        << "set title 'dyson sweep: success rate'\n"
        << (medians ? fmt::format("set y2label 'median iteration of the first success'\n"
                                  "set y2tics {}\nset ytics nomirror\nset y2range [0:*]\n",
                                  median_step)
                    : "")
        << fmt::format(
               "plot 'table.csv' skip 1 using {0}:{1}:{2}:{3}{4} with yerrorbars pt 7 lw 2 "
               "title 'rate', '' skip 1 using {0}:{1} with lines dt 2 notitle",
               x, k + 3, k + 4, k + 5, labels);
    // gnuplot refuses a series without a single point: the medians only when a cell learned.
    if (medians) {
      out << fmt::format(
          ", '' skip 1 using {}:{} axes x1y2 with points pt 4 ps 1.5 "
          "title 'median first success'",
          x, k + 6);
    }
    out << "\n";
  }
  try {
    // The folder is the shell's argument, not part of its script.
    const int status = compiler::run_process(
        {"sh", "-c", "cd \"$1\" && exec gnuplot table.gnuplot", "sh", directory.string()});
    if (status != 0) {
      errors << "dyson sweep: gnuplot could not draw " << (directory / "table.png").string()
             << " (exit status " << status
             << "; is gnuplot installed? Debian: apt-get install gnuplot-nox)\n";
      return false;
    }
  } catch (const compiler::ProcessError& e) {
    errors << "dyson sweep: no picture: " << e.what() << "\n";
    return false;
  }
  return true;
}

}  // namespace dyson::cli::sweep
