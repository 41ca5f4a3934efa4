// Fuzz target: any bytes as a .dysonrec file (docs/recording.md), through Recording::read() as
// `dyson view` and `dyson movie` open one, then every accessor they use on every frame, body,
// contact point, joint coordinate and signal the file says it has. A bad file must come out as a
// RecordingError (what both commands print); a crash, an out-of-bounds read, or any other
// exception (an accessor throws std::out_of_range only for indices past what the file declares)
// is a finding.
#include <cstddef>
#include <cstdint>

#include "runtime/recording/reader.hpp"
#include "tests/fuzz/scratch_folder.hpp"

namespace {

namespace recording = dyson::runtime::recording;

// Sums what the accessors return, so that every read happens.
double read_everything(const recording::Recording& r) {
  double sum = static_cast<double>(r.truncated_bytes() + r.body_names().size() +
                                   r.signal_names().size() + r.system().size());
  for (const recording::IterationSummary& iteration : r.iterations()) sum += iteration.duration;
  const recording::FrameLayout& layout = r.layout();
  for (std::size_t frame = 0; frame < r.num_frames(); ++frame) {
    sum += r.time(frame) + r.iteration(frame);
    for (std::size_t body = 0; body < layout.bodies; ++body) sum += r.body_pose(frame, body)[6];
    for (std::size_t point = 0; point < layout.contacts; ++point) sum += r.contact(frame, point)[7];
    for (std::size_t k = 0; k < layout.positions; ++k) sum += r.position(frame, k);
    for (std::size_t k = 0; k < layout.signals; ++k) sum += r.signal(frame, k);
  }
  return sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dyson::fuzz::ScratchFolder folder;
  const auto file = folder.write("input.dysonrec", data, size);
  try {
    volatile double sum = read_everything(recording::Recording::read(file));
    (void)sum;
  } catch (const recording::RecordingError&) {
  }
  return 0;
}
