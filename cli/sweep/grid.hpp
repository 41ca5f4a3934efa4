// The cells of a sweep: the product of its grids, each a parameter and the values it takes
// (`--grid NAME=V1,V2,...` or `--grid NAME=FROM:TO:STEP`). Cells are numbered 1, 2, ... in the
// product's order, the last grid varying fastest, so that a cell's number names the same values
// in every run of the same sweep (what --resume relies on).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dyson::cli::sweep {

class GridError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// At most this many cells in a sweep (and values in one grid): a sweep is a list of runs, and a
// list of more than a million training runs is a mistyped range.
inline constexpr std::size_t kCellLimit = 1'000'000;

struct Grid {
  std::string name;                 // a parameter, as `--set` names it ("learn.seed")
  std::vector<std::string> values;  // as `--set` takes them
};

// Parses "NAME=V1,V2,..." (finite numbers, as `--set` takes them) or "NAME=FROM:TO:STEP" (numbers;
// TO included when the steps reach it within rounding; the values written with as many decimals as
// FROM and STEP have, so that 0.15:0.19:0.01 gives 0.15, 0.16, ... 0.19). Throws GridError saying
// what is wrong.
Grid parse_grid(std::string_view text);

class Cells {
 public:
  // Throws GridError for two grids of one name or more than kCellLimit cells.
  explicit Cells(std::vector<Grid> grids);

  const std::vector<Grid>& grids() const { return grids_; }
  std::size_t count() const { return count_; }
  // The values of cell `number` (1 ... count()), one per grid.
  std::vector<std::string> values(std::size_t number) const;

 private:
  std::vector<Grid> grids_;
  std::size_t count_ = 1;
};

}  // namespace dyson::cli::sweep
