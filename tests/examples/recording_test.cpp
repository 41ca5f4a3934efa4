// Recordings of the shipped examples as `dyson run --record` writes them: the hopper's recorded
// body poses against its trace, the foot's contact points against the ground, and a run killed
// with SIGKILL leaving a recording that opens up to its last frame.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/recording/reader.hpp"
#include "tests/support/dyson_run.hpp"

namespace dyson::examples {
namespace {

namespace fs = std::filesystem;
using runtime::recording::Recording;
using test_support::read_trace;
using test_support::WorkDirectory;

// The body's recorded position is the trace's x, y, z at the same instant (the recording stores
// floats: 1e-6 m at these distances), and the recorded signals are the trace's doubles exactly.
// A contact point the recording says touches is inside the (flat) ground, pushed up; one that
// does not is above it, with no force.
TEST(Recording, HopperPosesAreTheTracesAndContactsTouchTheGround) {
  WorkDirectory work;
  const fs::path recording = work.file("hopper.dysonrec"), trace = work.file("hopper.csv");
  const auto run = work.run("examples/hopper/hopper.dnd",
                            {"--until", "2", "--signals", "x,y,z,touch", "--record",
                             recording.string(), "--trace", trace.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const Recording r = Recording::read(recording);
  const test_support::Trace t = read_trace(trace);
  std::map<double, std::size_t> row_at;
  const std::vector<double> times = t.column("time");
  for (std::size_t i = 0; i < times.size(); ++i) row_at[times[i]] = i;
  const std::vector<double> x = t.column("x"), y = t.column("y"), z = t.column("z");
  ASSERT_EQ(r.body_names().at(0), "body");
  ASSERT_EQ(r.num_frames(), 121u);  // 2 s at 60 Hz, t = 0 included
  std::size_t touching = 0;
  for (std::size_t f = 0; f < r.num_frames(); ++f) {
    const auto row = row_at.find(r.time(f));
    ASSERT_NE(row, row_at.end()) << "no trace row at " << r.time(f);
    const auto pose = r.body_pose(f, 0);
    EXPECT_NEAR(pose[0], x[row->second], 1e-6);
    EXPECT_NEAR(pose[1], y[row->second], 1e-6);
    EXPECT_NEAR(pose[2], z[row->second], 1e-6);
    EXPECT_EQ(r.signal(f, 0), x[row->second]);
    for (std::size_t c = 0; c < r.layout().contacts; ++c) {
      const auto contact = r.contact(f, c);  // x y z, state, normal force, force x y z
      if (contact[3] == 0.0f) {
        EXPECT_GE(contact[2], -1e-6) << "a free point is above the flat ground";
        EXPECT_EQ(contact[4], 0.0f);
        continue;
      }
      ++touching;
      // Inside the penalty ground (k_n = 10^4 N/m: centimetres at a landing), pushed up.
      EXPECT_LE(contact[2], 1e-6);
      EXPECT_GT(contact[2], -0.05);
      EXPECT_GE(contact[4], 0.0f);
      EXPECT_GE(contact[7], 0.0f);
    }
  }
  EXPECT_GT(touching, 0u);  // it lands and hops within 2 s
}

// SIGKILL in the middle of a run (the pendulum, swinging for ever): the recording opens, with
// frames up to the kill.
TEST(Recording, KilledRunLeavesARecordingThatOpens) {
  WorkDirectory work;
  const fs::path recording = work.file("killed.dysonrec");
  // Build (and cache) the simulator first, so that the kill lands in the simulation.
  ASSERT_EQ(work.run("examples/pendulum/pendulum.dnd", {"--until", "0"}).exit_code, 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::chdir(DYSON_SOURCE_DIR);
    ::setenv("DYSON_CACHE_DIR", DYSON_TEST_CACHE_DIR, 1);
    ::execl(DYSON_EXECUTABLE, DYSON_EXECUTABLE, "run", "examples/pendulum/pendulum.dnd", "--until",
            "100000", "--quiet", "--record", recording.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Until the recording has grown past a few frames.
  for (int attempt = 0; attempt < 200; ++attempt) {
    ::usleep(50'000);
    std::error_code error;
    if (fs::file_size(recording, error) > 100'000 && !error) break;
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const Recording r = Recording::read(recording);
  EXPECT_GT(r.num_frames(), 50u);
  EXPECT_GT(r.time(r.num_frames() - 1), 0.5);
}

}  // namespace
}  // namespace dyson::examples
