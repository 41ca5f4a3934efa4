// DIR/sweep.csv: one row per finished cell, appended as cells finish, each row one write(2) on a
// file opened O_APPEND and synced before the next cell is handed out, so that a crash, a kill or
// a full disk loses at most the rows being written, never one already there. A row cut short (a
// kill in mid-write, a full disk) has no final newline; reading ignores it and the next append
// first cuts it off. When the sweep is complete the file is rewritten in cell order, so that the
// same sweep gives the same file however many workers ran it (wall times aside).
//
// Columns: cell, one per grid, status (ok | error | crashed), exit_status, iterations,
// first_success (the first iteration that learned; empty if none did), falls (iterations that
// ended failed), simulated_s, wall_s, one per summary signal (its value at the end of the last
// iteration), message (the run's error, for status error or crashed).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dyson::cli::sweep {

class ResultsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CellResult {
  std::size_t cell = 0;
  std::vector<std::string> values;  // one per grid
  std::string status;               // ok, error, crashed
  int exit_status = 0;
  std::int64_t iterations = 0;
  std::optional<std::int64_t> first_success;
  std::int64_t falls = 0;
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
  std::vector<std::string> final_values;  // one per summary signal ("" if no iteration ended)
  std::string message;

  bool operator==(const CellResult&) const = default;
};

struct ResultsLayout {
  std::vector<std::string> grids;
  std::vector<std::string> summary_signals;

  std::string header() const;
  std::string row(const CellResult& result) const;  // with its newline
  // Throws ResultsError for a line that is not a row of this layout.
  CellResult parse_row(std::string_view line) const;
};

// The rows of an existing results file (a row cut short ignored), checked against `layout`.
// Throws ResultsError for another header or a malformed row, naming the file and line.
std::vector<CellResult> read_results(const std::filesystem::path& path,
                                     const ResultsLayout& layout);

class ResultsFile {
 public:
  // Creates the file with its header, or (`resume`) opens an existing one, cutting off a row cut
  // short. Throws ResultsError when it cannot.
  ResultsFile(std::filesystem::path path, ResultsLayout layout, bool resume);
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  const ResultsLayout& layout() const { return layout_; }
  // Appends and syncs one row. Throws ResultsError (the disk is full, ...).
  void append(const CellResult& result);
  // Rewrites the file with `results` in cell order (through a temporary file and a rename); it
  // takes no appends after that.
  void rewrite_sorted(std::vector<CellResult> results);

 private:
  std::filesystem::path path_;
  ResultsLayout layout_;
  int fd_ = -1;
};

// CSV (RFC 4180): a field quoted when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view text);
// Splits one CSV record (no line break outside quotes); nullopt when a quote is not closed.
std::optional<std::vector<std::string>> split_csv(std::string_view line);

}  // namespace dyson::cli::sweep
