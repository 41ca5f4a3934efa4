// Fuzz target: any bytes as a sweep's results file (DIR/sweep.csv, which `dyson sweep --resume`
// reads back) and as a cell's iteration summary (DIR/cells/N/summary.csv). Each must come out
// as rows or as a ResultsError naming the file and line; every row read must write back to a
// row that reads back the same; resuming the file (which cuts off a row cut short) must either
// work or refuse with a ResultsError. A crash, a hang, any other exception is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "cli/sweep/cell_runner.hpp"
#include "cli/sweep/results_file.hpp"
#include "tests/fuzz/scratch_folder.hpp"

namespace {

namespace sweep = dyson::cli::sweep;

const sweep::ResultsLayout kLayout{{"learn.seed", "learn.k1_max"}, {"laps", "k1"}};

void read_back(const std::filesystem::path& path) {
  try {
    for (const sweep::CellResult& result : sweep::read_results(path, kLayout)) {
      const std::string row = kLayout.row(result);
      const sweep::CellResult again =
          kLayout.parse_row(std::string_view(row).substr(0, row.size() - 1));
      if (kLayout.row(again) != row) __builtin_trap();  // a row that does not read back as itself
    }
  } catch (const sweep::ResultsError&) {
  }
  try {
    sweep::ResultsFile resumed(path, kLayout, true);
  } catch (const sweep::ResultsError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dyson::fuzz::ScratchFolder folder;
  read_back(folder.write("sweep.csv", data, size));

  sweep::CellCommand command;
  command.summary_signals = {"laps", "k1"};
  for (const bool needs_succeeded : {false, true}) {
    command.success_needs_succeeded = needs_succeeded;
    sweep::CellResult result;
    try {
      sweep::read_iteration_summary(folder.write("summary.csv", data, size), command, result);
    } catch (const sweep::ResultsError&) {
    }
  }
  return 0;
}
