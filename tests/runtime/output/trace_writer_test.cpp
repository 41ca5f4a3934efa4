#include "runtime/output/trace_writer.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"
#include "tests/runtime/allocation_counter.hpp"
#include "tests/runtime/scratch_directory.hpp"

namespace dyson::runtime::output {
namespace {

using testing::read_text;
using testing::ScratchDirectory;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The header names time and each column; booleans are written as 0 and 1.
TEST(TraceWriter, WritesHeaderAndRows) {
  ScratchDirectory dir;
  double a = 0.5;
  bool flag = false;
  const SignalInfo columns[] = {{"a", SignalType::real, &a, "t.dnd:1"},
                                {"hold.flag", SignalType::boolean, &flag, "t.dnd:2"}};
  TraceWriter trace(dir.file("out.csv"), columns);
  trace.write_row(0.0);
  a = -2.0;
  flag = true;
  trace.write_row(0.25);
  trace.commit();
  EXPECT_EQ(read_text(dir.file("out.csv")), "time,a,hold.flag\n0,0.5,0\n0.25,-2,1\n");
  EXPECT_EQ(trace.rows(), 2u);
  EXPECT_EQ(trace.columns(), 3u);
}

// With an interval of 3, the rows of calls 0, 3, 6 are kept; a new iteration starts counting again.
TEST(TraceWriter, IntervalKeepsEveryNthRowFromEachIterationsStart) {
  ScratchDirectory dir;
  double a = 0.0;
  const SignalInfo columns[] = {{"a", SignalType::real, &a, "t.dnd:1"}};
  TraceWriter trace(dir.file("out.csv"), columns, true);
  trace.set_interval(3);
  for (int k = 0; k < 7; ++k) {
    a = k;
    trace.write_row(0.1 * k);
  }
  trace.set_iteration(2);
  for (int k = 0; k < 2; ++k) {
    a = 10 + k;
    trace.write_row(0.1 * k);
  }
  trace.commit();
  EXPECT_EQ(read_text(dir.file("out.csv")),
            "iteration,time,a\n1,0,0\n1,0.30000000000000004,3\n1,0.6000000000000001,6\n2,0,10\n");
  EXPECT_EQ(trace.rows(), 4u);
}

// An event's row is written whatever the interval and does not count as one of its rows.
TEST(TraceWriter, EventRowsAreKeptAndNotCountedByTheInterval) {
  ScratchDirectory dir;
  double a = 0.0;
  const SignalInfo columns[] = {{"a", SignalType::real, &a, "t.dnd:1"}};
  TraceWriter trace(dir.file("out.csv"), columns);
  trace.set_interval(2);
  for (int k = 0; k < 4; ++k) {
    a = k;
    trace.write_row(k);
    if (k == 0) {
      a = 0.5;
      trace.write_event_row(0.5);
    }
  }
  // A row skipped after the event (t = 3) is still what keep_last_row() writes.
  trace.keep_last_row();
  trace.commit();
  EXPECT_EQ(read_text(dir.file("out.csv")), "time,a\n0,0\n0.5,0.5\n2,2\n3,3\n");
}

// Parsing the written numbers gives back bit-identical doubles.
TEST(TraceWriter, NumbersRoundTripBitExactly) {
  ScratchDirectory dir;
  double value = 0.0;
  const SignalInfo columns[] = {{"value", SignalType::real, &value, "t.dnd:1"}};
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      -0.0,
                                      5e-324,
                                      2.2250738585072014e-308,
                                      std::numeric_limits<double>::max(),
                                      std::sqrt(2.0),
                                      -1e100};
  {
    TraceWriter trace(dir.file("out.csv"), columns);
    for (std::size_t i = 0; i < values.size(); ++i) {
      value = values[i];
      trace.write_row(static_cast<double>(i) * 0.1);
    }
    trace.commit();
  }
  const std::vector<std::string> lines = lines_of(read_text(dir.file("out.csv")));
  ASSERT_EQ(lines.size(), values.size() + 1);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& line = lines[i + 1];
    const auto comma = line.find(',');
    const auto time = parse_finite_double(line.substr(0, comma));
    const auto parsed = parse_finite_double(line.substr(comma + 1));
    ASSERT_TRUE(time && parsed) << line;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*time),
              std::bit_cast<std::uint64_t>(static_cast<double>(i) * 0.1));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*parsed), std::bit_cast<std::uint64_t>(values[i]));
  }
}

// Until commit the trace exists only as PATH.partial; commit renames it over an older PATH.
TEST(TraceWriter, FinalNameAppearsOnlyOnCommit) {
  ScratchDirectory dir;
  const std::string path = dir.file("out.csv");
  { std::ofstream(path) << "old trace\n"; }
  double a = 1.0;
  const SignalInfo columns[] = {{"a", SignalType::real, &a, "t.dnd:1"}};
  TraceWriter trace(path, columns);
  trace.write_row(0.0);
  EXPECT_TRUE(std::filesystem::exists(path + ".partial"));
  EXPECT_EQ(read_text(path), "old trace\n");
  trace.commit();
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_EQ(read_text(path), "time,a\n0,1\n");
}

// A trace abandoned without commit (a run stopped by an error) leaves no file at all.
TEST(TraceWriter, AbandonedTraceLeavesNoFile) {
  ScratchDirectory dir;
  {
    TraceWriter trace(dir.file("out.csv"), {});
    trace.write_row(0.0);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// An uncreatable path is a RunError naming the path and the system's reason, and leaves no file.
TEST(TraceWriter, UnwritablePathIsRunErrorAndLeavesNoFile) {
  ScratchDirectory dir;
  const std::string path = dir.file("missing/out.csv");
  try {
    TraceWriter trace(path, {});
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// A failed rename (PATH is a non-empty directory) is a RunError and removes the partial file.
TEST(TraceWriter, FailedRenameIsRunErrorAndLeavesNoPartialFile) {
  ScratchDirectory dir;
  const std::string path = dir.file("out.csv");
  std::filesystem::create_directories(path + "/inside");
  TraceWriter trace(path, {});
  trace.write_row(0.0);
  EXPECT_THROW(trace.commit(), RunError);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_TRUE(std::filesystem::is_directory(path));
}

// A write that fails (here: the file-size limit, as a full disk would) is a RunError, and no
// file is left under either name.
TEST(TraceWriter, FailedWriteIsRunErrorAndLeavesNoFile) {
  ScratchDirectory dir;
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  double a = 1.0 / 3.0;
  const SignalInfo columns[] = {{"a", SignalType::real, &a, "t.dnd:1"}};
  bool threw = false;
  try {
    TraceWriter trace(dir.file("out.csv"), columns);
    for (int k = 0; k < 100000; ++k) trace.write_row(k * 1e-3);
    trace.commit();
  } catch (const RunError& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("out.csv.partial"), std::string::npos) << e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// A trace much larger than the buffer comes out whole, and rows allocate nothing.
TEST(TraceWriter, LargeTraceIsWholeAndRowsAllocateNothing) {
  ScratchDirectory dir;
  double a = 0.0;
  bool b = false;
  const SignalInfo columns[] = {{"a", SignalType::real, &a, "t.dnd:1"},
                                {"b", SignalType::boolean, &b, "t.dnd:2"}};
  TraceWriter trace(dir.file("out.csv"), columns);
  const int rows = 200000;  // about 8 MB: several buffer flushes
  const std::size_t before = testing::allocation_count();
  for (int k = 0; k < rows; ++k) {
    a = std::sin(k * 1e-3);
    b = k % 2 == 1;
    trace.write_row(k * 1e-3);
  }
  EXPECT_EQ(testing::allocation_count(), before);
  trace.commit();
  const std::vector<std::string> lines = lines_of(read_text(dir.file("out.csv")));
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(rows) + 1);
  EXPECT_EQ(lines.back(), format_double((rows - 1) * 1e-3) + "," +
                              format_double(std::sin((rows - 1) * 1e-3)) + ",1");
}

}  // namespace
}  // namespace dyson::runtime::output
