// A trace in Dyson's CSV format (runtime/output/trace_writer.hpp) read into columns of doubles:
// a header `time,<signal>,...`, or `iteration,time,<signal>,...` for a training run (time
// starts at 0 again in each iteration), then one row per logged step. Bad files are refused
// with located errors, `FILE:LINE: error: ...`: a missing header or `time` column, a row with
// the wrong number of fields, a field that is not a number, a time that is not finite or goes
// back within an iteration.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace dyson::cli::trace_compare {

// A bad trace file, worded `FILE[:LINE]: error: ...`.
class TraceTableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The rows of one iteration: [begin, end) (the whole trace when it has no iteration column).
struct IterationRows {
  double iteration = 0.0;
  std::size_t begin = 0;
  std::size_t end = 0;
};

struct TraceTable {
  std::string path;
  bool has_iteration = false;
  std::vector<double> iteration;  // the iteration column's values (empty without one)
  std::vector<double> time;
  // The signals' columns (not `iteration` or `time`), in the header's order.
  std::vector<std::string> signal_names;
  std::vector<std::vector<double>> signals;

  // The signal's column, or null.
  const std::vector<double>* signal(const std::string& name) const;
  // The rows of each iteration in order (one entry without an iteration column).
  std::vector<IterationRows> iterations() const;
};

// Reads the trace at `path`. Throws TraceTableError.
TraceTable read_trace_table(const std::filesystem::path& path);

}  // namespace dyson::cli::trace_compare
