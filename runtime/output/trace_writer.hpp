// The CSV trace of a run: a header `time,<signal>,...`, then one row per logged step. The trace
// of a training run of several iterations has a first column `iteration` (1, 2, ...; the time
// starts at 0 again in each iteration) and holds all of them. Numbers are
// written in their shortest round-trip form, so parsing the trace gives back the very doubles the
// simulation computed; booleans are 0/1.
//
// The file is written as PATH.partial and renamed over PATH only by `commit()`, after everything
// is flushed and synced: a crash or a full disk never leaves a half-written trace under the final
// name (a failed write removes the partial file, as does a writer destroyed uncommitted). A run
// that stops on an error or a signal commits what it has (simulation/run_command): the rows are
// whole, each one a good step, since the simulator logs a step only after checking it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "runtime/network.hpp"

namespace dyson::runtime::output {

class TraceWriter {
 public:
  // Creates PATH.partial and writes the header. The columns are read through their `value`
  // pointers at every `write_row`. Throws RunError (with the path and strerror) if it cannot.
  TraceWriter(std::string path, std::span<const SignalInfo> columns, bool iteration_column = false);
  // Removes PATH.partial unless `commit()` succeeded.
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // Appends the columns' current values as one row (only every `interval`-th call since the
  // iteration began, the first included: long training traces stay small). Allocates nothing.
  void write_row(double time);
  // Appends a row at an event located between grid times (simulation/simulator), whatever the
  // interval, without counting it as one of the interval's rows. Allocates nothing.
  void write_event_row(double time);
  // With an interval, writes the last row skipped since the last one written, if any: a run
  // that stops on an error keeps its last good step (simulation/run_command).
  void keep_last_row();
  // The `iteration` column's value in the following rows; the interval counts from here.
  void set_iteration(std::int64_t iteration) {
    iteration_ = iteration;
    calls_ = 0;
    has_skipped_ = false;
  }
  // Log every `steps`-th row (>= 1; 1, the default: every row).
  void set_interval(std::int64_t steps) { interval_ = steps < 1 ? 1 : steps; }

  // Flushes, syncs and closes PATH.partial, then renames it to PATH.
  void commit();

  const std::string& path() const { return path_; }
  std::size_t rows() const { return rows_; }
  // The time and iteration of the last row written (meaningful when rows() > 0).
  double last_time() const { return last_time_; }
  std::int64_t last_iteration() const { return last_iteration_; }
  // Including the time column.
  std::size_t columns() const { return columns_.size() + (iteration_column_ ? 2 : 1); }
  bool has_iteration_column() const { return iteration_column_; }

 private:
  // Appends one row: `value(c)` is column c's value (a boolean as 0 or 1).
  template <typename Value>
  void append_row(double time, const Value& value);
  void flush();
  [[noreturn]] void fail(const char* what, int error);
  void discard();

  std::string path_;
  std::string partial_path_;
  std::vector<SignalInfo> columns_;
  std::vector<double> skipped_;  // the values of the last row skipped, per column
  double last_time_skipped_ = 0.0;
  bool has_skipped_ = false;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::size_t row_capacity_ = 0;  // the most characters one row can take
  std::size_t rows_ = 0;
  int fd_ = -1;
  bool committed_ = false;
  bool iteration_column_ = false;
  std::int64_t iteration_ = 1;
  std::int64_t interval_ = 1;
  std::int64_t calls_ = 0;
  double last_time_ = 0.0;
  std::int64_t last_iteration_ = 1;
};

}  // namespace dyson::runtime::output
