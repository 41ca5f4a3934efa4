// Recordings written by a Recorder during real runs and read back by Recording::read: frame
// times, poses against the trace and against the hinge's rotation, training iterations, and the
// file's behaviour when cut short or from a future version.
#include "runtime/recording/recorder.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "runtime/output/number_text.hpp"
#include "runtime/output/trace_writer.hpp"
#include "runtime/recording/reader.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/simulator.hpp"
#include "tests/runtime/scratch_directory.hpp"
#include "tests/runtime/test_networks.hpp"

namespace dyson::runtime::recording {
namespace {

namespace fs = std::filesystem;
using simulation::make_step_grid;
using simulation::Simulator;
using simulation::StepGrid;
using testing::PassivePlantNetwork;
using testing::read_text;
using testing::ScratchDirectory;

// The example pendulum (a rod on a hinge about y, hanging down at q = 0), released at 1 rad.
struct Pendulum {
  std::string urdf = read_text(DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf");
  PlantDescription description{"arm", DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf",
                               urdf.c_str(), 1, 1};
  PassivePlantNetwork network{description, 1.0, 0.0};
  Simulator simulator{network};
};

// Records `until` seconds of the pendulum at `rate` into `path`, with a trace of every step.
void record_pendulum(Pendulum& p, const std::string& path, const std::string& trace_path,
                     double until, double rate) {
  std::string warnings;
  const std::span<const SignalInfo> signals = p.network.signals();
  Recorder recorder({path, rate, false, signals, {}, {}, false}, p.network, p.simulator.plant(),
                    warnings);
  output::TraceWriter trace(trace_path, signals);
  recorder.begin_iteration(1);
  const StepGrid grid = make_step_grid(until, 1e-3);
  const auto result = p.simulator.run(grid, &trace, {}, nullptr, &recorder);
  recorder.end_iteration(result.final_time, p.simulator.state(), IterationEnd::time_limit);
  recorder.close();
  trace.commit();
  EXPECT_EQ(warnings, "");
}

// The trace's rows by time: time -> q.
std::vector<std::pair<double, double>> trace_rows(const std::string& path) {
  std::vector<std::pair<double, double>> rows;
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    const std::size_t second = line.find(',', comma + 1);
    rows.emplace_back(
        output::parse_finite_double(line.substr(0, comma)).value(),
        output::parse_finite_double(line.substr(comma + 1, second - comma - 1)).value());
  }
  return rows;
}

// Frames are the first steps at or after each k / 60 s, with their exact times; the recorded
// q is the trace's at the same time, and the rod's recorded rotation is q about the hinge's y.
TEST(Recorder, FramesAtTheRateMatchTheTraceAndTheKinematics) {
  ScratchDirectory dir;
  Pendulum p;
  const std::string path = dir.file("pendulum.dysonrec"), trace = dir.file("pendulum.csv");
  record_pendulum(p, path, trace, 1.0, 60.0);
  const Recording r = Recording::read(path);
  ASSERT_EQ(r.num_frames(), 61u);  // t = 0 and one per 1/60 s up to 1 s (the last is t = 1)
  EXPECT_EQ(r.truncated_bytes(), 0u);
  const auto rows = trace_rows(trace);
  for (std::size_t k = 0; k < r.num_frames(); ++k) {
    const double t = r.time(k);
    EXPECT_GE(t, static_cast<double>(k) / 60.0 - 1e-12) << k;
    EXPECT_LT(t, static_cast<double>(k) / 60.0 + 1e-3) << k;
    // The trace has a row at every step: the one at this very time.
    const auto row = std::find_if(rows.begin(), rows.end(), [&](auto& x) { return x.first == t; });
    ASSERT_NE(row, rows.end()) << t;
    EXPECT_EQ(r.signal(k, 0), row->second) << t;  // signals are stored as doubles: exact
    EXPECT_FLOAT_EQ(r.position(k, 0), static_cast<float>(row->second));
    const auto pose = r.body_pose(k, 0);
    EXPECT_NEAR(pose[0], 0.0, 1e-7);  // the hinge is 1.5 m above the world's origin
    EXPECT_NEAR(pose[2], 1.5, 1e-7);
    // A rotation by q about +y: (x, y, z, w) = (0, sin q/2, 0, cos q/2), up to the sign.
    const double half = row->second / 2.0;
    const double sign = pose[6] < 0.0 ? -1.0 : 1.0;
    EXPECT_NEAR(sign * pose[3], 0.0, 1e-6);
    EXPECT_NEAR(sign * pose[4], std::sin(half), 1e-6);
    EXPECT_NEAR(sign * pose[5], 0.0, 1e-6);
    EXPECT_NEAR(sign * pose[6], std::cos(half), 1e-6);
  }
  // The pendulum swings: the recorded angle goes through zero and back.
  EXPECT_LT(r.signal(30, 0), 0.9);
}

// The header names the scene: the rod as a body, the URDF's shapes (the pivot on the world, the
// rod and its bob on the rod), the signals; it parses as JSON.
TEST(Recorder, HeaderDescribesTheScene) {
  ScratchDirectory dir;
  Pendulum p;
  const std::string path = dir.file("pendulum.dysonrec");
  record_pendulum(p, path, dir.file("t.csv"), 0.1, 60.0);
  const Recording r = Recording::read(path);
  EXPECT_EQ(r.system(), "passive");
  EXPECT_EQ(r.body_names(), std::vector<std::string>{"rod"});
  EXPECT_EQ(r.signal_names(), (std::vector<std::string>{"q", "v"}));
  const auto header = nlohmann::json::parse(r.header_json());
  EXPECT_EQ(header.at("version"), 1);
  EXPECT_EQ(header.at("joints").at(0).at("name"), "hinge");
  const auto& visuals = header.at("visuals");
  ASSERT_EQ(visuals.size(), 3u);
  EXPECT_EQ(visuals[0].at("body"), -1);
  EXPECT_EQ(visuals[0].at("geometry").at("type"), "cylinder");
  EXPECT_EQ(visuals[1].at("body"), 0);
  EXPECT_EQ(visuals[1].at("geometry").at("length"), 1.0);
  EXPECT_EQ(visuals[1].at("origin").at("xyz"), nlohmann::json({0.0, 0.0, -0.5}));
  for (const auto& visual : visuals) EXPECT_FALSE(visual.at("generated").get<bool>());
}

// Training iterations are told apart in the frames, and each has its end record.
TEST(Recorder, TrainingIterationsHaveTheirIndexAndEnd) {
  ScratchDirectory dir;
  Pendulum p;
  const std::string path = dir.file("train.dysonrec");
  {
    std::string warnings;
    Recorder recorder({path, 30.0, true, p.network.signals(), {}, {}, false}, p.network,
                      p.simulator.plant(), warnings);
    for (std::int64_t iteration = 1; iteration <= 3; ++iteration) {
      recorder.begin_iteration(iteration);
      const StepGrid grid = make_step_grid(0.1 * static_cast<double>(iteration), 1e-3);
      const auto result = p.simulator.run(grid, nullptr, {}, nullptr, &recorder);
      recorder.end_iteration(result.final_time, p.simulator.state(),
                             iteration == 2 ? IterationEnd::failed : IterationEnd::time_limit);
    }
  }
  const Recording r = Recording::read(path);
  ASSERT_EQ(r.iterations().size(), 3u);
  for (std::uint32_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r.iterations()[k].iteration, k + 1);
    EXPECT_NEAR(r.iterations()[k].duration, 0.1 * (k + 1), 1e-12);
  }
  EXPECT_EQ(r.iterations()[1].end, IterationEnd::failed);
  EXPECT_EQ(r.iteration(0), 1u);
  EXPECT_EQ(r.iteration(r.num_frames() - 1), 3u);
  EXPECT_EQ(r.time(r.num_frames() - 1), 0.1 * 3.0);  // the last instant is always a frame
}

// A network without a plant (an oscillator written as integrators) drawn with a URDF whose hinge
// is posed from its signal x: the rod's recorded rotation is x about the hinge's y, and q is x.
TEST(Recorder, DrawsAModelPosedBySignalsForAPlantWrittenInDnd) {
  ScratchDirectory dir;
  testing::HarmonicOscillator network;
  Simulator simulator(network);
  const std::string path = dir.file("oscillator.dysonrec");
  const std::vector<std::string> joints = {"hinge=x"};
  {
    std::string warnings;
    Recorder recorder({path, 10.0, false, network.signals(),
                       DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf", joints, false},
                      network, nullptr, warnings);
    recorder.begin_iteration(1);
    const auto result = simulator.run(make_step_grid(1.0, 1e-3), nullptr, {}, nullptr, &recorder);
    recorder.end_iteration(result.final_time, simulator.state(), IterationEnd::time_limit);
  }
  const Recording r = Recording::read(path);
  ASSERT_EQ(r.num_frames(), 11u);
  EXPECT_EQ(r.body_names(), std::vector<std::string>{"rod"});
  for (std::size_t k = 0; k < r.num_frames(); ++k) {
    const double x = r.signal(k, 0);
    EXPECT_NEAR(x, std::cos(r.time(k)), 1e-6);  // x0 cos(omega t), as the network computes
    EXPECT_FLOAT_EQ(r.position(k, 0), static_cast<float>(x));
    const auto pose = r.body_pose(k, 0);
    const double sign = pose[6] < 0.0 ? -1.0 : 1.0;
    EXPECT_NEAR(sign * pose[4], std::sin(x / 2.0), 1e-6);
    EXPECT_NEAR(sign * pose[6], std::cos(x / 2.0), 1e-6);
  }
}

// A model to draw is refused where it does not fit: a network that has a plant, an unknown joint
// or signal (with the nearest names).
TEST(Recorder, SignalDrivenModelErrorsNameTheCulprit) {
  ScratchDirectory dir;
  testing::HarmonicOscillator network;
  const std::string urdf = DYSON_SOURCE_DIR "/examples/pendulum/pendulum.urdf";
  const auto message = [&](std::vector<std::string> joints, plant::PlantModel* plant) {
    try {
      std::string warnings;
      Recorder({dir.file("r.dysonrec"), 60.0, false, network.signals(), urdf, joints, false},
               network, plant, warnings);
    } catch (const RunError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"hinj=x"}, nullptr).find("has no joint 'hinj'; did you mean 'hinge'?"),
            std::string::npos);
  EXPECT_NE(message({"hinge=xx"}, nullptr).find("unknown signal 'xx'"), std::string::npos);
  EXPECT_NE(message({"hinge"}, nullptr).find("write JOINT=SIGNAL"), std::string::npos);
  Pendulum p;
  EXPECT_NE(message({"hinge=x"}, p.simulator.plant()).find("has a plant of its own"),
            std::string::npos);
}

// A resumed training run continues its recording: the frames of the iteration a crash cut short
// are dropped and that iteration is recorded again, once; another run's recording is refused.
TEST(Recorder, ResumedRunContinuesItsRecording) {
  ScratchDirectory dir;
  Pendulum p;
  const std::string path = dir.file("train.dysonrec");
  const StepGrid grid = make_step_grid(0.2, 1e-3);
  const auto iterations = [&](std::int64_t first, std::int64_t last, bool resume) {
    std::string warnings;
    Recorder recorder({path, 30.0, true, p.network.signals(), {}, {}, resume}, p.network,
                      p.simulator.plant(), warnings);
    for (std::int64_t k = first; k <= last; ++k) {
      recorder.begin_iteration(k);
      const auto result = p.simulator.run(grid, nullptr, {}, nullptr, &recorder);
      recorder.end_iteration(result.final_time, p.simulator.state(), IterationEnd::time_limit);
    }
    // The "crash": iteration last + 1 recorded in part, with no end record.
    recorder.begin_iteration(last + 1);
    p.simulator.run(make_step_grid(0.1, 1e-3), nullptr, {}, nullptr, &recorder);
  };
  iterations(1, 3, false);
  iterations(4, 5, true);  // the checkpoint held 3 iterations
  const Recording r = Recording::read(path);
  ASSERT_EQ(r.iterations().size(), 6u);  // 1..5, and the cut-short 6
  for (std::uint32_t k = 0; k < 6; ++k) EXPECT_EQ(r.iterations()[k].iteration, k + 1);
  // Iteration 4, cut short the first time, has as many frames as any whole iteration.
  std::size_t first = 0, fourth = 0;
  for (std::size_t f = 0; f < r.num_frames(); ++f) {
    first += r.iteration(f) == 1;
    fourth += r.iteration(f) == 4;
  }
  EXPECT_EQ(first, 7u);  // 0.2 s at 30 Hz: t = 0, 1/30, ..., 0.2
  EXPECT_EQ(fourth, first);
  // A recording of other signals is not this run's: refused, and left as it was.
  const std::string before = read_text(path);
  std::string warnings;
  Recorder other({path, 30.0, true, p.network.signals().first(1), {}, {}, true}, p.network,
                 p.simulator.plant(), warnings);
  EXPECT_THROW(other.begin_iteration(4), RunError);
  EXPECT_EQ(read_text(path), before);
}

// A file cut anywhere (a killed run) opens up to its last complete record and says how much
// was cut.
TEST(Recorder, TruncatedFileOpensUpToItsLastCompleteFrame) {
  ScratchDirectory dir;
  Pendulum p;
  const std::string path = dir.file("full.dysonrec");
  record_pendulum(p, path, dir.file("t.csv"), 0.5, 60.0);
  const Recording full = Recording::read(path);
  const std::string bytes = read_text(path);
  const std::size_t frame = kRecordHeadBytes + full.layout().frame_bytes();
  const std::string cut = dir.file("cut.dysonrec");
  // Drop the end record and the last frame but 3 bytes.
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 24 - frame + 3);
  const Recording r = Recording::read(cut);
  EXPECT_EQ(r.num_frames(), full.num_frames() - 1);
  EXPECT_EQ(r.truncated_bytes(), 3u);
  EXPECT_EQ(r.time(r.num_frames() - 1), full.time(full.num_frames() - 2));
}

// A newer version, or not a recording at all, is refused with a message that says so.
TEST(Recorder, FutureVersionAndForeignFilesAreRefusedClearly) {
  ScratchDirectory dir;
  Pendulum p;
  const std::string path = dir.file("v1.dysonrec");
  record_pendulum(p, path, dir.file("t.csv"), 0.1, 60.0);
  std::string bytes = read_text(path);
  bytes[8] = 2;
  const std::string future = dir.file("v2.dysonrec");
  std::ofstream(future, std::ios::binary) << bytes;
  try {
    Recording::read(future);
    ADD_FAILURE() << "no error";
  } catch (const RecordingError& e) {
    EXPECT_EQ(std::string(e.what()),
              future +
                  ": error: recording version 2 is newer than this Dyson reads (version 1); "
                  "update Dyson");
  }
  const std::string foreign = dir.file("trace.csv");
  std::ofstream(foreign) << "time,x\n0,1\n";
  EXPECT_THROW(
      {
        try {
          Recording::read(foreign);
        } catch (const RecordingError& e) {
          EXPECT_NE(std::string(e.what()).find("not a Dyson recording"), std::string::npos);
          throw;
        }
      },
      RecordingError);
}

// A recording file of `header` (padded to 8 bytes) and one frame record of 16 bytes (time and
// iteration); its path.
std::string recording_with_header(ScratchDirectory& dir, const std::string& name,
                                  std::string header) {
  header.resize((header.size() + 7) / 8 * 8, ' ');
  std::string bytes = "DYSONREC";
  const auto u32 = [&](std::uint32_t value) {
    for (int i = 0; i < 4; ++i) bytes += static_cast<char>(value >> (8 * i) & 0xff);
  };
  u32(1);
  u32(static_cast<std::uint32_t>(header.size()));
  bytes += header;
  u32(1);
  u32(16);
  bytes += std::string(16, '\0');
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// What Recording::read says of `path` ("no error" if it reads).
std::string read_error(const std::string& path) {
  try {
    Recording::read(path);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "no error";
}

// A header whose nq makes the frame layout overflow (4 nq wraps to 0, so that frame_bytes 16
// "agrees") is refused, instead of frames of 16 bytes read as 2^62 coordinates (found by
// tests/fuzz/recording_fuzz.cpp: a heap read out of bounds).
TEST(Recorder, HeaderWithMoreCoordinatesThanAFrameHoldsIsRefused) {
  ScratchDirectory dir;
  const std::string path = recording_with_header(
      dir, "overflow.dysonrec",
      R"({"system": "s", "training": false, "bodies": [], "signals": [], "contacts": [],)"
      R"( "nq": 4611686018427387904, "frame_bytes": 16})");
  EXPECT_EQ(read_error(path),
            path +
                ": error: nq 4611686018427387904: more joint coordinates than a frame "
                "record holds");
}

// A count written as a number beyond size_t's range (a float in JSON) is refused, not cast
// (undefined: found by CI's run of tests/fuzz/recording_fuzz.cpp).
TEST(Recorder, HeaderCountWrittenAsAFloatIsRefused) {
  ScratchDirectory dir;
  const std::string path = recording_with_header(
      dir, "float.dysonrec",
      R"({"system": "s", "training": false, "bodies": [], "signals": [], "contacts": [],)"
      R"( "nq": 23058430092136939152, "frame_bytes": 16})");
  EXPECT_EQ(read_error(path), path +
                                  ": error: the recording header's 'nq' is 2.305843009213694e+19, "
                                  "not a non-negative integer");
}

}  // namespace
}  // namespace dyson::runtime::recording
